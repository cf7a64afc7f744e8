"""GeometricSystemPlotter's granular swimmer as the tests run it, and its Octave reference."""

import numpy as np
from support.tools import CONFIG, REPO

NAMES = ['alpha1', 'alpha2']
MAT = CONFIG / 'measured' / 'Granular_Local_Connection_Matrix.mat'
REFERENCE = REPO / 'test' / 'data' / 'sysplotter_granular_reference.csv'
# The reference's mode column: sysplotter's None, 3link, EvenOdd.
MODES = {1: 'none', 2: 'three_link', 3: 'even_odd'}
GRANULAR = {
    'chain.link_names': ['tail', 'middle', 'head'],
    'chain.link_lengths': [1.0 / 3.0] * 3,
    'chain.joint_names': NAMES,
    # The base is the tail: the table's centered frame is not g_b, so the node moves
    # A from the table's frame to g_b and back to beta.
    'chain.base_link': 'tail',
    'body_frame.type': 'centered',
    'twist.source': 'connection',
    'physics.model': 'table',
    'physics.connection_table': str(MAT),
    'physics.table_length_scale': 1.0 / 3.0,
}


def reference_rows(mode=None):
    """
    Return the Octave rows (test/data/README.md), those of one mode if given.

    Columns: mode, a1, a2, adot1, adot2, X1 X2 Y1 Y2 T1 T2 (A), xi (x, y, theta).
    """
    rows = np.loadtxt(REFERENCE, delimiter=',', comments='#')
    assert rows.shape == (144, 14) and np.all(np.isfinite(rows))
    return rows if mode is None else rows[rows[:, 0] == mode]

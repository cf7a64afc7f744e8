"""
A min_perturbation table builder the test holds: "while it computes" is a state, not a timing.

:class:`GatedBuilder` stands for ``min_perturbation.load_or_compute`` and
computes only once the test opens its gate.  With it: the swimmer whose body
frame is changed to a table's (:data:`SWIMMER`, :data:`TABLE`, a grid small
enough to compute in well under a second) and :func:`serial_urdf`, a URDF of
such a chain.  Used by the configuration manager's tests and the node's.
"""

import threading

from planar_kinematics.locomotion import min_perturbation
# The shared swimmer, named here beside TABLE: test/pipeline/runtime/test_manager.py and
# test/ros/test_node_tables.py import both from this module.
from support.chains import SWIMMER  # noqa: F401

TABLE = {'body_frame.type': 'min_perturbation', 'body_frame.min_perturbation.range': 0.6,
         'body_frame.min_perturbation.points': 7}
GATE_TIMEOUT = 20.0   # s: a broken caller must not hang the suite
REAL_LOAD_OR_COMPUTE = min_perturbation.load_or_compute


class GatedBuilder:
    """Stands for min_perturbation.load_or_compute; computes only once the gate opens."""

    def __init__(self, outcome=None):
        self.gate = threading.Event()
        self.calls = 0
        self.finished = threading.Event()
        self.outcome = outcome    # None: the real table; an exception: raised

    def __call__(self, *arguments, log=None):
        self.calls += 1
        try:
            if not self.gate.wait(GATE_TIMEOUT):
                raise RuntimeError('the test never opened the gate')
            if self.outcome is not None:
                raise self.outcome
            return REAL_LOAD_OR_COMPUTE(*arguments, log=log)
        finally:
            self.finished.set()


def serial_urdf(lengths):
    """Return a URDF of a planar serial chain: links l1.., revolute z joints j1.. at x = L."""
    links = ''.join(f'<link name="l{i + 1}"/>' for i in range(len(lengths)))
    joints = ''.join(
        f'<joint name="j{i + 1}" type="revolute"><parent link="l{i + 1}"/>'
        f'<child link="l{i + 2}"/><origin xyz="{length} 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
        for i, length in enumerate(lengths[:-1]))
    return f'<?xml version="1.0"?><robot name="chain">{links}{joints}</robot>'

"""
World-frame test helpers shared by the world tests of core, pipeline and ros.

Chain configs (built on support.chains'), pose comparison with wrapped angles,
and beta's matrix built by hand from reference_kinematics' frames (never by the
code under test).
"""

import math

import numpy as np
import pytest

from support import reference_kinematics as ref
from support.chains import FOUR_LINK, UNEQUAL_THREE
from support.oracles import fd_jacobians, fd_representations, world_poses  # noqa: F401

TOL = 1e-9
FD_TOL = 1e-6
EPS = 1e-5

THREE_LINK = dict(UNEQUAL_THREE, **{
    'chain.link_masses': [1.0, 2.0, 1.5],
    'publish.frames': ['proximal', 'medial', 'distal'],
})
FOUR_PRISMATIC = dict(FOUR_LINK, **{
    'chain.joint_types': ['revolute', 'prismatic', 'revolute'],
    'chain.base_link': 's1',
    'body_frame.type': 'centered',
    'body_frame.offset': [0.1, -0.2, 0.3],
    'publish.frames': ['medial', 'distal'],
})
POINTS = ('proximal', 'medial', 'distal')


def wrap(theta):
    return math.remainder(theta, 2.0 * math.pi)


def assert_pose(got, expected, tol=TOL):
    got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    np.testing.assert_allclose(got[:2], expected[:2], rtol=0, atol=tol)
    assert abs(wrap(got[2] - expected[2])) < tol, (got, expected)


def desc(config):
    chain = config.chain
    return {'link_lengths': chain.link_lengths, 'joint_types': chain.joint_types,
            'base': chain.base, 'base_link': chain.base_link, 'base_pose': chain.base_pose}


def reference_beta(config, r, f, g, h):
    """Return beta's matrix for the body frames used here, from the reference frames."""
    bf = config.body_frame.frame
    if bf.kind == 'link':
        B = (f, g, h)[POINTS.index(bf.point)][bf.link]
    elif bf.kind == 'com_mean':
        w = config.chain.link_masses / config.chain.link_masses.sum()
        angles = np.unwrap([math.atan2(G[1, 0], G[0, 0]) for G in g])
        # Link angles are the cumulative joint angles; unwrap keeps them continuous.
        xy = np.einsum('i,ij->j', w, g[:, :2, 2])
        B = ref.mat([xy[0], xy[1], float(w @ angles)])
    else:
        pytest.skip('no hand-made reference for this body frame')
    return B @ ref.mat(bf.offset)

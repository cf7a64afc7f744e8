"""
The same physical motion described from different base links gives the same twists.

Link body velocities are properties of the motion, not of the base link chosen
to describe it: with base b1 and input xi_b1, every frame has some twist; with
base b2 and xi_b2 = the twist of g_b2 found in the first computation, every
frame must have the same twist.  The same holds for generalized body frames and
between a fixed chain and the mobile chain built from its links.
"""

import itertools

import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
import pytest

from support import reference_kinematics as ref

TOL = 1e-10


def _pair(N, b1, b2, seed):
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, 'mobile', base_link=b1)
    chain_1 = Chain.from_description(**desc)
    chain_2 = Chain.from_description(**dict(desc, base_link=b2))
    r = ref.random_joints(rng, desc['joint_types'])
    return rng, chain_1, chain_2, r


PAIRS = [(N, b1, b2) for N in range(2, 8) for b1, b2 in itertools.permutations(range(N), 2)
         if (N + b1 + 2 * b2) % 3 == 0 or N <= 3]


@pytest.mark.parametrize('N, b1, b2', PAIRS)
def test_link_twists_do_not_depend_on_the_base_link(N, b1, b2):
    rng, chain_1, chain_2, r = _pair(N, b1, b2, seed=10 * N + b1 + 100 * b2)
    r_dot, xi_b1 = rng.normal(size=N - 1), rng.normal(size=3)
    twists_1 = chain_1.body_velocities(r, r_dot, xi_b1)
    xi_b2 = twists_1.g[b2]
    twists_2 = chain_2.body_velocities(r, r_dot, xi_b2)
    for name, a, b in zip('fgh', twists_1, twists_2):
        np.testing.assert_allclose(b, a, atol=TOL, err_msg=name)
    # The Jacobians agree on the same motion too.
    J_1, J_2 = chain_1.jacobians(r), chain_2.jacobians(r)
    for a, b in zip(J_1, J_2):
        np.testing.assert_allclose(b @ np.concatenate([xi_b2, r_dot]),
                                   a @ np.concatenate([xi_b1, r_dot]), atol=TOL)
    # Poses relative to g_b2 are the poses relative to g_b1 moved by (g_b2 in b1)^-1.
    frames_1, frames_2 = chain_1.forward_kinematics(r), chain_2.forward_kinematics(r)
    to_2 = np.linalg.inv(ref.mat(frames_1.g[b2]))
    for a, b in zip(frames_1, frames_2):
        np.testing.assert_allclose(ref.mat(b), to_2 @ ref.mat(a), atol=TOL)
        # Angles shift uniformly, without wrapping.
        np.testing.assert_allclose(b[:, 2], a[:, 2] - frames_1.g[b2, 2], atol=TOL)


@pytest.mark.parametrize('kind, link, point', [('com_mean', '', 'medial'),
                                               ('centered', '', 'medial'),
                                               ('link', 'link_0', 'distal'),
                                               ('link', 'link_3', 'proximal')])
@pytest.mark.parametrize('N, b1, b2', [(4, 0, 3), (5, 2, 4), (6, 5, 1), (7, 3, 0)])
def test_body_frame_twist_does_not_depend_on_the_base_link(kind, link, point, N, b1, b2):
    rng, chain_1, chain_2, r = _pair(N, b1, b2, seed=N * b1 + b2)
    offset = (0.2, -0.1, 0.6)
    bf_1 = BodyFrame.from_description(chain_1, kind, link=link, point=point, offset=offset)
    bf_2 = BodyFrame.from_description(chain_2, kind, link=link, point=point, offset=offset)
    r_dot, xi_b1 = rng.normal(size=N - 1), rng.normal(size=3)
    links_1, xi_beta_1 = body_velocities(bf_1, r, r_dot, xi_b1)
    xi_b2 = links_1.g[b2]
    links_2, xi_beta_2 = body_velocities(bf_2, r, r_dot, xi_b2)
    np.testing.assert_allclose(xi_beta_2, xi_beta_1, atol=TOL)
    # Driving both with beta's own twist gives the same link twists.
    links_body_1, _ = body_velocities(bf_1, r, r_dot, xi_beta_1, input_frame='body')
    links_body_2, _ = body_velocities(bf_2, r, r_dot, xi_beta_1, input_frame='body')
    for a, b, c in zip(links_1, links_body_1, links_body_2):
        np.testing.assert_allclose(b, a, atol=TOL)
        np.testing.assert_allclose(c, a, atol=TOL)
    # beta relative to g_b2 is beta relative to g_b1 seen from g_b2.
    g_b2_in_1 = chain_1.forward_kinematics(r).g[b2]
    np.testing.assert_allclose(ref.mat(bf_2.beta(r)),
                               np.linalg.inv(ref.mat(g_b2_in_1)) @ ref.mat(bf_1.beta(r)),
                               atol=TOL)
    np.testing.assert_allclose(bf_2.beta(r)[2], bf_1.beta(r)[2] - g_b2_in_1[2], atol=TOL)


@pytest.mark.parametrize('N', [1, 2, 5, 8])
def test_fixed_chain_is_a_mobile_chain_driven_by_its_first_link(N):
    # A fixed chain moves like the mobile chain of the same links whose base link 1 has
    # the twist that the fixed chain gives link 1 (joint 1 is then part of xi_b).
    rng = np.random.default_rng(40 + N)
    desc = ref.random_chain(rng, N, 'fixed')
    fixed = Chain.from_description(**desc)
    mobile = Chain.from_description(desc['link_names'], desc['link_lengths'],
                                    desc['joint_names'][1:], desc['joint_types'][1:],
                                    base_link=0)
    r = ref.random_joints(rng, desc['joint_types'])
    r_dot = rng.normal(size=N)
    twists_fixed = fixed.body_velocities(r, r_dot)
    twists_mobile = mobile.body_velocities(r[1:], r_dot[1:], twists_fixed.g[0])
    for a, b in zip(twists_fixed, twists_mobile):
        np.testing.assert_allclose(b, a, atol=TOL)

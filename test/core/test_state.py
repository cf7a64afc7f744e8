"""
The kinematic state of one configuration against the batch path and the readable formulation.

One propagation (BodyFrame.state) feeds every per-message output; each reading
of it is held equal, on random chains and every kind of body frame, to the
same quantity computed from joint values by another route: the iterative
Jacobians of chain.py (eq. 2.37) for twists, the batch kernels for poses in
beta and for beta's spatial Jacobian, and the numpy connection for A and M.
"""

from hypothesis import given, strategies as st
import numpy as np
from planar_kinematics.core import world
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain, POINTS
from planar_kinematics.core.covariance import linear_maps
from planar_kinematics.locomotion.connection import (body_velocity_from_shape, Connection,
                                                     Drag, local_connection)
import pytest

from support.strategies import chains, close, PROPERTY_SETTINGS

KINDS = ('link', 'centered', 'com_mean')


def _frame(case, kind, data):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    link = data.draw(st.integers(0, chain.N - 1), label='link')
    point = data.draw(st.sampled_from(POINTS), label='point')
    offset = data.draw(st.sampled_from([(0.0, 0.0, 0.0), (0.3, -0.2, 0.7)]), label='offset')
    return chain, BodyFrame.from_description(chain, kind, link=link, point=point, offset=offset)


@pytest.mark.parametrize('kind', KINDS)
@PROPERTY_SETTINGS
@given(chains(max_links=12), st.data())
def test_state_twists_equal_jacobians_times_rates_for_either_input_frame(kind, case, data):
    _, r, r_dot, xi_b = case
    chain, bf = _frame(case, kind, data)
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    state = bf.state(r.tolist(), r_dot.tolist(), xi_b.tolist())
    for point, J in zip(POINTS, chain.jacobians(r)):
        close(np.array(state.twists(point)), J @ q_dot, 1e-9)
        close(state.twist_array(point), J @ q_dot, 1e-9)
    xi_beta = bf.jacobian(r) @ q_dot
    close(np.array(state.beta_twist()), xi_beta, 1e-9)
    # beta from the means propagated with the state (com_mean) and summed after agree.
    fused = bf.beta_of_state(state)
    state.means = None
    close(np.array(bf.beta_of_state(state)), np.array(fused), 1e-12)
    if chain.mobile:
        # xi given as beta's velocity: the state is the same motion.
        body = bf.state(r.tolist(), r_dot.tolist(), xi_beta.tolist(), 'body')
        close(np.array(body.beta_twist()), xi_beta, 1e-9)
        for point in POINTS:
            close(np.array(body.twists(point)), np.array(state.twists(point)), 1e-9)
        # The shape-induced state plus xi_b later is the same state.
        later = bf.state(r.tolist(), r_dot.tolist())
        later.add_base_twist(complex(xi_b[0], xi_b[1]), xi_b[2])
        close(np.array(later.twists('medial')), np.array(state.twists('medial')), 1e-12)
        close(np.array(later.beta_twist()), np.array(state.beta_twist()), 1e-12)


@pytest.mark.parametrize('kind', KINDS)
@PROPERTY_SETTINGS
@given(chains(max_links=12), st.data())
def test_state_poses_and_jacobians_equal_the_batch_path(kind, case, data):
    _, r, r_dot, xi_b = case
    chain, bf = _frame(case, kind, data)
    state = bf.state(r.tolist(), r_dot.tolist(), xi_b.tolist())
    close(state.beta_pose(), bf.beta(r), 1e-10)
    expected = world.poses_in_beta(bf, r)
    for got, want in zip(state.poses_in_beta(), expected):
        got = np.array(got)
        close(got[:, :2], want[:, :2], 1e-10)
        close(np.remainder(got[:, 2] - want[:, 2] + np.pi, 2 * np.pi), np.pi, 1e-10)
    for got, want in zip(bf.spatial_jacobian(state), bf.spatial_jacobian(r)):
        close(got, want, 1e-10)
    maps = linear_maps(bf, state)
    for got, want in zip(maps.links, chain.jacobians(r)):
        close(got, want, 1e-10)
    close(maps.beta, bf.jacobian(r), 1e-10)


@PROPERTY_SETTINGS
@given(chains(max_links=10), st.data())
def test_connection_from_the_state_equals_the_readable_formulation(case, data):
    desc, r, r_dot, _ = case
    desc = dict(desc, base='mobile')
    desc['joint_names'] = desc['joint_names'][:len(desc['link_names']) - 1]
    desc['joint_types'] = desc['joint_types'][:len(desc['link_names']) - 1]
    r, r_dot = r[:len(desc['joint_names'])], r_dot[:len(desc['joint_names'])]
    chain = Chain.from_description(**desc)
    drag = Drag.from_description(chain, 1.3, data.draw(st.sampled_from([2.0, 30.0])))
    connection = Connection(chain, drag)
    bf = BodyFrame.from_description(chain, 'com_mean')
    state = bf.state(r.tolist(), r_dot.tolist())
    A = local_connection(chain, drag, r)
    close(np.array(connection.local_connection_one(state)), A, 1e-9)
    A_state, M_state = connection.metric(state)
    A_r, M_r = connection.metric(r)
    close(A_state, A, 1e-9)
    close(M_state, M_r, 1e-9)
    # xi = -A r_dot, on rows of floats and on arrays, against the product written out.
    xi = [-sum(A[row, j] * r_dot[j] for j in range(chain.n)) for row in range(3)]
    close(np.array(body_velocity_from_shape(A.tolist(), r_dot.tolist())), xi, 1e-12)
    close(body_velocity_from_shape(A, r_dot), xi, 1e-12)

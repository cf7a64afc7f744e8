"""
Property tests over random chains of 1 to 40 links (hypothesis, profile from conftest).

Every drawn chain has random lengths, masses, joint types, base link, mobile or
fixed base and base pose; the properties are the defining ones: Jacobian
columns equal finite differences of the reference forward kinematics, the
direct body velocities equal J q_dot, and xi_beta and its inverse round-trip.
"""

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
from planar_kinematics.body_frame import body_velocities, BodyFrame
from planar_kinematics.chain import Chain

import reference_kinematics as ref

# max_examples, derandomize and database come from the hypothesis profile conftest
# loads (PLANAR_KINEMATICS_HYPOTHESIS: fast, the default, or thorough).
PROPERTY_SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _floats(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


@st.composite
def chains(draw, max_links=40, min_links=1, bases=('mobile', 'fixed')):
    """Draw (description, r, r_dot, xi_b) for a random chain of min_links to max_links."""
    N = draw(st.integers(min_links, max_links))
    base = draw(st.sampled_from(list(bases)))
    n = N - 1 if base == 'mobile' else N
    desc = {
        'link_names': [f'link_{i}' for i in range(N)],
        'link_lengths': np.array(draw(st.lists(_floats(0.05, 2.0), min_size=N, max_size=N))),
        'joint_names': [f'joint_{k}' for k in range(n)],
        'joint_types': draw(st.lists(st.sampled_from(['revolute', 'prismatic']),
                                     min_size=n, max_size=n)),
        'link_masses': np.array(draw(st.lists(_floats(0.1, 5.0), min_size=N, max_size=N))),
        'base': base,
        'base_link': draw(st.integers(0, N - 1)) if base == 'mobile' else 0,
        'base_pose': np.array(draw(st.tuples(_floats(-5, 5), _floats(-5, 5), _floats(-4, 4)))),
    }
    r = np.array(draw(st.lists(_floats(-3.0, 3.0), min_size=n, max_size=n)))
    r_dot = np.array(draw(st.lists(_floats(-2.0, 2.0), min_size=n, max_size=n)))
    xi_b = np.array(draw(st.tuples(_floats(-2, 2), _floats(-2, 2), _floats(-2, 2))))
    return desc, r, r_dot, xi_b


def _close(actual, expected, tol):
    # Absolute tolerance scaled by the size of the values (long chains reach ~100 m).
    scale = 1.0 + np.max(np.abs(expected), initial=0.0)
    np.testing.assert_allclose(actual, expected, atol=tol * scale, rtol=0.0)


@PROPERTY_SETTINGS
@given(chains(), st.data())
def test_jacobian_columns_match_finite_differences(case, data):
    desc, r, _, _ = case
    chain = Chain.from_description(**desc)
    J = chain.jacobians(r)
    col0 = 3 if chain.mobile else 0
    k = data.draw(st.integers(0, 2), label='frame')
    name = 'fgh'[k]
    if chain.n:
        columns = data.draw(st.lists(st.integers(0, chain.n - 1), min_size=1, max_size=3,
                                     unique=True), label='columns')
        fd = ref.body_fd(lambda R: ref.chain_frames(desc, R)[k], r, columns=columns)
        _close(J._asdict()[name][..., [col0 + c for c in columns]], fd, 1e-6)
    if chain.mobile:
        P = ref.chain_frames(desc, r)[k]
        _close(J._asdict()[name][..., :3], ref.base_fd(lambda: P), 1e-6)


@PROPERTY_SETTINGS
@given(chains())
def test_body_velocities_equal_jacobian_times_rates(case):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    J = chain.jacobians(r)
    twists = chain.body_velocities(r, r_dot, xi_b)
    for a, b in zip(twists, J):
        _close(a, b @ q_dot, 1e-10)


@PROPERTY_SETTINGS
@given(chains(), st.sampled_from(['link', 'centered', 'com_mean']),
       st.sampled_from(['proximal', 'medial', 'distal']), st.data())
def test_xi_beta_round_trip(case, kind, point, data):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    link = data.draw(st.integers(0, chain.N - 1), label='link') if kind == 'link' else ''
    offset = data.draw(st.tuples(_floats(-1, 1), _floats(-1, 1), _floats(-3, 3)), label='offset')
    bf = BodyFrame.from_description(chain, kind, link=link, point=point, offset=offset)
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    xi_beta = bf.xi_beta(r, r_dot, xi_b)
    _close(xi_beta, bf.jacobian(r) @ q_dot, 1e-10)
    if chain.mobile:
        _close(bf.xi_b_from_xi_beta(r, r_dot, xi_beta), xi_b, 1e-10)
        _close(bf.xi_beta(r, r_dot, bf.xi_b_from_xi_beta(r, r_dot, xi_b)), xi_b, 1e-10)
        links, xi_beta_back = body_velocities(bf, r, r_dot, xi_beta, input_frame='body')
        _close(xi_beta_back, xi_beta, 1e-10)
        for a, b in zip(links, chain.body_velocities(r, r_dot, xi_b)):
            _close(a, b, 1e-10)


@PROPERTY_SETTINGS
@given(chains(), st.sampled_from(['link', 'centered', 'com_mean']), st.data())
def test_single_configuration_update_equals_jacobian_times_rates(case, kind, data):
    # BodyFrame.update (plain Python, the node's path) against the iterative Jacobians.
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    link = data.draw(st.integers(0, chain.N - 1), label='link')
    bf = BodyFrame.from_description(chain, kind, link=link, point='distal')
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    links, xi_beta = bf.update(r.tolist(), r_dot.tolist(), xi_b.tolist())
    for name, J in zip(('proximal', 'medial', 'distal'), chain.jacobians(r)):
        _close(np.array(links[name]), J @ q_dot, 1e-9)
    _close(np.array(xi_beta), bf.jacobian(r) @ q_dot, 1e-9)

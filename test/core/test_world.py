"""
World-frame outputs of the core (planar_kinematics.core.world) against closed forms.

Odometry is checked against the closed-form constant-twist motion written out
here (a circle, and a straight line), and against products of matrix
exponentials (reference_kinematics) when the twist changes.  Representations
are checked against their definitions on matrices, link poses against forward
kinematics multiplied out in reference_kinematics (one update's world outputs:
test/pipeline/runtime/test_world_outputs.py).  No expected value is computed by
planar_kinematics.core.world.
"""

import math

import numpy as np
from planar_kinematics.core import world
from planar_kinematics.pipeline.config.parameters import build_config, PARAMETERS
from planar_kinematics.pipeline.runtime import world_outputs
import pytest

from support import reference_kinematics as ref
from support.chains import FIXED_RP
from support.world_reference import (assert_pose as _assert_pose, desc as _desc,
                                     reference_beta as _reference_beta, THREE_LINK,
                                     wrap as _wrap)

TOL = 1e-9
FD_TOL = 1e-6
EPS = 1e-5


def _circle(xi, t):
    """Return exp(t xi) from the identity, written out: the constant-twist circle."""
    vx, vy, w = xi
    s, c = math.sin(w * t), math.cos(w * t)
    return np.array([(vx * s - vy * (1.0 - c)) / w, (vx * (1.0 - c) + vy * s) / w, w * t])


# -- integrate and Odometry --------------------------------------------------------

def test_integrate_is_right_multiplication_by_the_matrix_exponential():
    rng = np.random.default_rng(0)
    for _ in range(20):
        g = rng.uniform(-2.0, 2.0, 3)
        xi = rng.uniform(-2.0, 2.0, 3)
        dt = rng.uniform(0.01, 1.5)
        expected = ref.xyt(ref.mat(g) @ ref.expm(ref.hat(xi * dt)))
        _assert_pose(world.integrate(g, xi, dt), expected, 1e-12)


@pytest.mark.parametrize('xi', [(0.4, -0.25, 1.3), (-1.1, 0.6, -0.35), (0.0, 0.9, 2.5)])
def test_odometry_follows_the_closed_form_circle_over_1000_irregular_steps(xi):
    rng = np.random.default_rng(1)
    odometry = world.Odometry()
    t0 = 1234.5
    t = t0
    assert odometry.step(t, xi) is None
    _assert_pose(odometry.pose, (0.0, 0.0, 0.0))
    for _ in range(1000):
        t += rng.choice([0.001, 0.01, 0.02]) * rng.uniform(0.1, 1.0)   # irregular dt
        assert odometry.step(t, xi) is None
        _assert_pose(odometry.pose, _circle(xi, t - t0))
        # Wrapped at every step, not only where the last one happens to land.
        assert abs(odometry.pose[2]) <= math.pi, f'theta = {odometry.pose[2]} is not wrapped'
    assert odometry.stamp == t


def test_odometry_from_a_start_pose_and_on_a_straight_line():
    g0 = np.array([2.0, -1.0, 2.8])
    xi = (0.3, 0.5, 0.0)
    odometry = world.Odometry(pose=g0)
    times = np.cumsum(np.random.default_rng(2).uniform(0.001, 0.05, 300))
    for t in times:
        assert odometry.step(t, xi) is None
    duration = times[-1] - times[0]
    # omega = 0: the body moves along (v_x, v_y) turned by theta_0.
    c, s = math.cos(g0[2]), math.sin(g0[2])
    expected = [g0[0] + duration * (c * xi[0] - s * xi[1]),
                g0[1] + duration * (s * xi[0] + c * xi[1]), g0[2]]
    _assert_pose(odometry.pose, expected)


def test_odometry_holds_the_previous_twist_over_each_interval():
    rng = np.random.default_rng(3)
    odometry = world.Odometry(pose=(0.5, 0.25, -1.0))
    expected = ref.mat([0.5, 0.25, -1.0])
    t, held = 10.0, None
    for _ in range(25):
        xi = rng.uniform(-1.5, 1.5, 3)
        dt = rng.uniform(0.01, 0.3)
        if held is not None:
            expected = expected @ ref.expm(ref.hat(held * dt))
        t = t + dt if held is not None else t
        assert odometry.step(t, xi) is None
        held = xi
        _assert_pose(odometry.pose, ref.xyt(expected), 1e-10)


def test_out_of_order_repeated_and_non_finite_updates_are_skipped():
    xi_a, xi_b = np.array([0.5, 0.1, 0.8]), np.array([-0.3, 0.2, -0.4])
    odometry = world.Odometry()
    odometry.step(1.0, xi_a)
    odometry.step(1.5, xi_b)
    state = (odometry.pose.copy(), odometry.stamp, odometry.xi.copy())
    bad = [(1.5, xi_a, 'repeats'), (1.25, xi_a, 'before'), (0.0, xi_b, 'before'),
           (2.0, [math.nan, 0.0, 0.0], 'non-finite'), (math.inf, xi_a, 'not finite'),
           (math.nan, xi_a, 'not finite')]
    for t, xi, word in bad:
        reason = odometry.step(t, xi)
        assert reason is not None and word in reason and 'skipped' in reason, reason
        np.testing.assert_array_equal(odometry.pose, state[0])
        assert odometry.stamp == state[1]
        np.testing.assert_array_equal(odometry.xi, state[2])
    # The skipped updates left no trace: the next one integrates from 1.5 with xi_b.
    assert odometry.step(2.0, xi_a) is None
    expected = ref.expm(ref.hat(0.5 * xi_a)) @ ref.expm(ref.hat(0.5 * xi_b))
    _assert_pose(odometry.pose, ref.xyt(expected), 1e-12)


def test_reset_returns_to_the_identity_and_restarts_at_the_next_stamp():
    odometry = world.Odometry()
    for k in range(5):
        odometry.step(1.0 + 0.1 * k, (1.0, 0.0, 0.5))
    assert np.linalg.norm(odometry.pose) > 0.1
    odometry.reset()
    np.testing.assert_array_equal(odometry.pose, np.zeros(3))
    assert odometry.stamp is None and odometry.xi is None
    # A stamp before the old ones is accepted after a reset (a replayed bag).
    assert odometry.step(0.5, (0.2, 0.0, 0.0)) is None
    np.testing.assert_array_equal(odometry.pose, np.zeros(3))
    assert odometry.step(0.75, (0.0, 0.0, 0.0)) is None
    _assert_pose(odometry.pose, (0.05, 0.0, 0.0), 1e-15)


# -- representations -----------------------------------------------------------------

def _samples(seed, count=30):
    rng = np.random.default_rng(seed)
    g = np.column_stack([rng.uniform(-3, 3, (count, 2)), rng.uniform(-math.pi, math.pi, count)])
    g[:4, 2] = [0.0, 1e-7, math.pi - 1e-9, -math.pi + 1e-9]
    return g, rng.uniform(-2, 2, (count, 3))


def test_body_representation_is_the_body_velocity():
    g, xi = _samples(4)
    np.testing.assert_array_equal(world.representation('body', g, xi), xi)


def test_spatial_representation_is_the_adjoint_by_its_definition():
    g, xi = _samples(5)
    expected = ref.Ad_of(ref.mat(g), xi)                 # hat(Ad_g xi) = G hat(xi) G^-1
    np.testing.assert_allclose(world.representation('spatial', g, xi), expected, atol=1e-12)
    # ... and the right-trivialised derivative of g exp(s xi): vee(g_dot g^-1).
    for p, x in zip(g[:5], xi[:5]):
        G = ref.mat(p)
        plus, minus = G @ ref.expm(ref.hat(EPS * x)), G @ ref.expm(ref.hat(-EPS * x))
        fd = ref.vee(ref.log_near_identity(plus @ ref.inv(minus))) / (2 * EPS)
        np.testing.assert_allclose(world.representation('spatial', p, x), fd, atol=FD_TOL)


def test_world_aligned_representation_is_g_dot():
    g, xi = _samples(6)
    got = world.representation('world_aligned', g, xi)
    for p, x, v in zip(g, xi, got):
        G = ref.mat(p)
        plus = ref.xyt(G @ ref.expm(ref.hat(EPS * x)))
        minus = ref.xyt(G @ ref.expm(ref.hat(-EPS * x)))
        diff = plus - minus
        diff[2] = _wrap(diff[2])
        np.testing.assert_allclose(v, diff / (2 * EPS), atol=FD_TOL)
        # The notes: xi^s = T_g R_{g^-1} g_dot, with T_g R_{g^-1} written out.
        T_gR_ginv = np.array([[1.0, 0.0, p[1]], [0.0, 1.0, -p[0]], [0.0, 0.0, 1.0]])
        np.testing.assert_allclose(T_gR_ginv @ v, world.representation('spatial', p, x),
                                   atol=1e-12)


def test_unknown_representation_is_refused():
    with pytest.raises(ValueError, match='representation'):
        world.representation('hybrid', np.zeros(3), np.zeros(3))


# -- poses relative to beta ------------------------------------------------------------

@pytest.mark.parametrize('params', [
    dict(THREE_LINK),
    dict(THREE_LINK, **{'body_frame.type': 'link', 'body_frame.link': 'link3',
                        'body_frame.point': 'proximal', 'body_frame.offset': [0.2, 0.1, -0.7]}),
    dict(FIXED_RP),
])
def test_poses_in_beta_match_reference_forward_kinematics(params):
    config = build_config(params)
    rng = np.random.default_rng(7)
    for _ in range(5):
        r = ref.random_joints(rng, config.chain.joint_types)
        f, g, h = ref.chain_frames(_desc(config), r)
        B_inv = ref.inv(_reference_beta(config, r, f, g, h))
        got = world.poses_in_beta(config.body_frame.frame, r)
        for name, frames in zip('fgh', (f, g, h)):
            for i in range(config.chain.N):
                _assert_pose(getattr(got, name)[i], ref.xyt(B_inv @ frames[i]), 1e-12)


def test_jacobian_column_labels_follow_the_chain_column_order():
    assert world.jacobian_columns(build_config(THREE_LINK).chain) == \
        ['xi_b.v_x', 'xi_b.v_y', 'xi_b.omega', 'alpha1', 'alpha2']
    assert world.jacobian_columns(build_config(FIXED_RP).chain) == ['alpha', 'delta']


# -- parameters ------------------------------------------------------------------------

def test_new_parameters_are_documented_with_their_defaults():
    expected = {'odometry.enabled': False, 'odometry.world_frame': 'odom',
                'publish.link_poses': False, 'publish.markers': False,
                'publish.representation': 'body', 'publish.jacobians': False}
    for name, default in expected.items():
        value = PARAMETERS[name].default
        assert value == default and type(value) is type(default), name
        assert PARAMETERS[name].type == type(default).__name__.replace('str', 'string'), name
    for kind in world.REPRESENTATIONS:
        assert kind in PARAMETERS['publish.representation'].description


@pytest.mark.parametrize('changes, words', [
    ({'odometry.enabled': 'yes'}, 'odometry.enabled'),
    ({'odometry.enabled': 1}, 'odometry.enabled'),
    ({'odometry.world_frame': ''}, 'odometry.world_frame'),
    ({'odometry.world_frame': 3}, 'odometry.world_frame'),
    ({'odometry.enabled': True, 'odometry.world_frame': 'body'}, 'odometry.world_frame'),
    ({'odometry.enabled': True, 'frame_prefix': 'r/', 'odometry.world_frame': 'r/body'},
     'odometry.world_frame'),
    ({'publish.link_poses': 'true'}, 'publish.link_poses'),
    ({'publish.markers': None}, 'publish.markers'),
    ({'publish.jacobians': 0}, 'publish.jacobians'),
    ({'publish.representation': 'world'}, 'publish.representation'),
    ({'publish.representation': ''}, 'publish.representation'),
    ({'publish.jacobians': True, 'chain.link_names': ['link1', 'link2', 'body_frame']},
     'publish.jacobians'),
])
def test_invalid_world_parameters_are_refused_by_name(changes, words):
    with pytest.raises(ValueError) as error:
        build_config(dict(THREE_LINK, **changes))
    assert str(error.value).startswith(words), str(error.value)


def test_odometry_needs_a_mobile_chain():
    with pytest.raises(ValueError, match='^odometry.enabled.*mobile'):
        build_config(dict(FIXED_RP, **{'odometry.enabled': True}))
    config = build_config(dict(FIXED_RP, **{'publish.representation': 'world_aligned'}))
    assert config.publish.representation == 'world_aligned' and world_outputs.enabled(config)

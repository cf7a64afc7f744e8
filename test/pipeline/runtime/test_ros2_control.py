"""
ros2_control's joint states: NaN velocities are estimated, the rest kept.

joint_state_broadcaster publishes NaN as the velocity of a joint without a
velocity state interface.  Fed through the pipeline as the node and the bag
tool feed it; expected twists from finite differences of the forward
kinematics (support.oracles.expected_fd) or the core's batch body velocities
at the true rates of analytic motions, never from the pipeline itself.
"""

import math

import numpy as np
from planar_kinematics.core.rate_estimators import AdaptiveKalman
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
from planar_kinematics.pipeline.runtime.inputs import InputTracker
import pytest
from support.model import model
from support.oracles import expected_core, expected_fd

NAN = math.nan
COUNT = 2.0 * math.pi / 4096
ARM = {
    'chain.link_names': ['link1', 'link2', 'link3'],
    'chain.link_lengths': [0.4, 0.3, 0.2],
    'chain.joint_names': ['j1', 'j2', 'j3'],
    'chain.base': 'fixed',
}
NAMES = ARM['chain.joint_names']
FINITE_DIFFERENCE = dict(ARM, **{'joint_states.velocity_estimator': 'finite_difference'})


def make(params):
    return pl.Pipeline(build_config(params))


def twists_of(update):
    """Return topic -> (v_x, v_y, omega) of a published update (medial frames and beta)."""
    out = {f'link_twists/{name}': np.array(v)
           for name, v in zip(ARM['chain.link_names'], update.links.g)}
    out['body_frame/twist'] = np.array(update.beta)
    return out


def assert_twists(update, expected, atol):
    assert update.outcome == pl.PUBLISHED, update.reason
    for topic, value in twists_of(update).items():
        np.testing.assert_allclose(value, expected[topic], rtol=0, atol=atol, err_msg=topic)


def motion(times, frequencies, amplitudes):
    """Return (r, r_dot), (T, 3): each joint a sum of sinusoids with its own phases."""
    w = 2.0 * math.pi * np.array(frequencies)
    phases = np.array([[0.1, 1.3, 2.9], [0.7, -2.1, 0.4], [-1.2, 0.5, 2.2]])
    angle = times[:, None, None] * w + phases                 # (T, 3 joints, 3)
    return ((np.array(amplitudes) * np.sin(angle)).sum(-1),
            (np.array(amplitudes) * w * np.cos(angle)).sum(-1))


def quantised(r):
    return np.round(np.asarray(r) / COUNT) * COUNT


SMOOTH = ((0.3, 0.7, 1.1), (0.8, 0.3, 0.1))
FAST = ((3.0, 4.2, 5.1), (0.25, 0.1, 0.05))


def test_a_nan_entry_is_estimated_and_the_finite_ones_kept():
    p, m = make(FINITE_DIFFERENCE), model(ARM)
    r0, r1 = [0.3, -0.2, 0.5], [0.35, -0.1, 0.45]
    # j2 has no velocity interface: it waits for its second position, the others do not.
    update = p.joint_state(1.0, NAMES, r0, [0.5, NAN, -0.25])
    assert update.outcome == pl.WAITING and "['j2']" in update.reason
    update = p.joint_state(1.02, NAMES, r1, [0.75, NAN, -0.5])
    r_dot = [0.75, (r1[1] - r0[1]) / (1.02 - 1.0), -0.5]
    assert p.inputs.r_dot_list == r_dot
    assert_twists(update, expected_fd(m, r1, r_dot), 1e-7)
    # Reordered and a subset, as a second broadcaster would send them.
    update = p.joint_state(1.04, ['j3', 'j2'], [0.4, -0.05], [NAN, 1.5])
    r_dot = [0.75, 1.5, (0.4 - r1[2]) / (1.04 - 1.02)]
    assert p.inputs.r_dot_list == r_dot
    assert_twists(update, expected_fd(m, [0.35, -0.05, 0.4], r_dot), 1e-7)


def test_the_adaptive_filter_gets_an_analytic_ramp_exactly_beside_given_rates():
    p = make(ARM)
    for k in range(50):
        t = 2.0 + 0.01 * k
        r = [0.1 * math.sin(t), 0.2 + 0.75 * (t - 2.0), -0.3]
        update = p.joint_state(t, NAMES, r, [0.1 * math.cos(t), NAN, 0.0])
        if k:
            assert update.outcome == pl.PUBLISHED, update.reason
            assert p.inputs.r_dot_list[0] == 0.1 * math.cos(t)   # the given rate, as given
            assert p.inputs.r_dot_list[1] == pytest.approx(0.75, abs=1e-9)
            assert_twists(update, expected_fd(model(ARM), r, [0.1 * math.cos(t), 0.75, 0.0]),
                          1e-7)


def test_all_nan_is_as_no_velocity_array():
    with_nan, without = make(ARM), make(ARM)
    times = 5.0 + np.arange(40) * 0.01
    r, _ = motion(times, *SMOOTH)
    for t, q in zip(times.tolist(), quantised(r).tolist()):
        assert with_nan.joint_state(t, NAMES, q, [NAN] * 3) == without.joint_state(t, NAMES, q, [])


@pytest.mark.parametrize('bad', [math.inf, -math.inf, 1e101])
def test_infinite_or_huge_velocities_stay_refused_and_a_nan_position_too(bad):
    p = make(ARM)
    p.joint_state(1.0, NAMES, [0.1, 0.2, 0.3], [0.0] * 3)
    update = p.joint_state(1.01, NAMES, [0.1, 0.2, 0.3], [NAN, bad, NAN])
    assert update.outcome == pl.DROPPED and update.kind == 'velocity'
    assert update.reason.endswith("velocity of ['j2']"), update.reason
    # ros2_control can send a NaN position too: nothing to estimate from, dropped whole.
    update = p.joint_state(1.01, NAMES, [0.1, NAN, 0.3], [NAN] * 3)
    assert update.outcome == pl.DROPPED and update.kind == 'position'
    assert p.inputs.latest == 1.0


def test_without_estimation_a_nan_rate_is_zero():
    p = make(dict(ARM, **{'joint_states.estimate_velocity': False}))
    update = p.joint_state(1.0, NAMES, [0.1, 0.2, 0.3], [0.5, NAN, NAN])
    assert p.inputs.r_dot_list == [0.5, 0.0, 0.0]
    assert_twists(update, expected_fd(model(ARM), [0.1, 0.2, 0.3], [0.5, 0.0, 0.0]), 1e-7)


def rms_twist_error(params, times, measured, r, r_dot, velocities):
    """Feed a stream; return (RMS twist error against the truth, answered fraction)."""
    p, m = make(params), model(ARM)
    squared, answered = [], 0
    for t, z, q, q_dot, v in zip(times.tolist(), measured.tolist(), r, r_dot, velocities):
        update = p.joint_state(t, NAMES, z, v)
        if update.outcome != pl.PUBLISHED:
            continue
        answered += 1
        truth = expected_core(m, q, q_dot)
        squared += [(value - truth[topic]) ** 2 for topic, value in twists_of(update).items()]
    return math.sqrt(float(np.mean(squared))), answered / len(times)


@pytest.mark.parametrize('frequencies, amplitudes, target', [(*SMOOTH, 0.6), (*FAST, 1.1)],
                         ids=['smooth', 'fast'])
def test_twists_beat_the_finite_difference_on_a_4096_count_encoder(
        frequencies, amplitudes, target):
    times = np.arange(1500) * 0.01
    r, r_dot = motion(times, frequencies, amplitudes)
    nan = [[NAN] * 3] * len(times)
    kalman, answered = rms_twist_error(ARM, times, quantised(r), r, r_dot, nan)
    fd, _ = rms_twist_error(FINITE_DIFFERENCE, times, quantised(r), r, r_dot, nan)
    assert kalman / fd <= target, (kalman, fd)
    assert answered == (len(times) - 1) / len(times)   # all but the first


def test_a_ros2_control_stream_with_nan_velocities_is_answered():
    # j1 has a velocity interface, j2 and j3 are position-only; jittered stamps.
    rng = np.random.default_rng(26)
    times = 100.0 + np.cumsum(rng.uniform(0.008, 0.012, 1000))
    r, r_dot = motion(times - 100.0, *SMOOTH)
    velocities = [[float(v), NAN, NAN] for v in r_dot[:, 0]]
    error, answered = rms_twist_error(ARM, times, quantised(r), r, r_dot, velocities)
    assert answered >= 0.98
    fd_error, _ = rms_twist_error(FINITE_DIFFERENCE, times, quantised(r), r, r_dot, velocities)
    assert error < fd_error


def test_gaps_and_time_jumps_restart_the_estimate():
    p = make(ARM)
    times = list(10.0 + np.arange(100) * 0.01)
    times += [times[-1] + 0.6 + 0.01 * k for k in range(50)]           # a 0.6 s gap
    times += [3.0 + 0.01 * k for k in range(50)]                       # the bag loops
    stamps = np.array(times)
    r = quantised(motion(stamps - 3.0, *SMOOTH)[0]).tolist()
    outcomes, rates = [], []
    for k, (t, q) in enumerate(zip(times, r)):
        update = p.joint_state(t, NAMES, q, [NAN] * 3)
        outcomes.append(update.outcome)
        rates.append(p.inputs.r_dot_list)
        if k == 100:
            assert p.gap is not None   # the pipeline reports the gap ...
            # ... and the estimate starts again from the positions on both sides of it.
            np.testing.assert_allclose(rates[-1], (np.array(q) - r[99]) / 0.6, rtol=1e-12)
        if k == 150:
            assert p.jumped == pytest.approx(times[149] - 3.0)
            assert update.outcome == pl.WAITING   # a fresh start: a second position is needed
        if k == 151:
            np.testing.assert_allclose(rates[-1], (np.array(q) - r[150]) / 0.01, rtol=1e-9)
    assert [k for k, outcome in enumerate(outcomes) if outcome != pl.PUBLISHED] == [0, 150]
    assert np.all(np.isfinite(rates))


def test_the_estimated_rates_carry_their_variance_into_the_covariances():
    params = dict(FINITE_DIFFERENCE, **{'twist.covariance': True,
                                        'joint_states.velocity_variance': [0.04]})
    p, m = make(params), model(ARM)
    r0, r1 = [0.3, -0.2, 0.5], [0.31, -0.25, 0.5]
    p.joint_state(1.0, NAMES, r0, [NAN, 0.5, 0.1])
    update = p.joint_state(1.02, NAMES, r1, [NAN, 0.5, 0.1])
    assert update.outcome == pl.PUBLISHED, update.reason
    variance = [2.0 * (2.0 * math.pi / 4096) ** 2 / 12.0 / 0.02 ** 2, 0.04, 0.04]
    # Each column of the Jacobian: the twists of a unit rate of one joint.
    columns = [expected_fd(m, r1, np.eye(3)[k]) for k in range(3)]
    sigma = update.covariances.sigma_links[1]     # the medial frames
    for i, name in enumerate(ARM['chain.link_names']):
        J = np.stack([column[f'link_twists/{name}'] for column in columns], axis=-1)
        np.testing.assert_allclose(sigma[i], J @ np.diag(variance) @ J.T, rtol=1e-6,
                                   atol=1e-12)
    # link1's medial frame turns with j1 alone: (0, L1 / 2 omega, omega).
    np.testing.assert_allclose(sigma[0], variance[0] * np.array(
        [[0.0, 0.0, 0.0], [0.0, 0.04, 0.2], [0.0, 0.2, 1.0]]), rtol=1e-9, atol=1e-15)
    # Rates given again: joint_states.velocity_variance again.
    update = p.joint_state(1.04, NAMES, r1, [0.0, 0.5, 0.1])
    assert p.inputs.r_dot_variance_list == [0.04] * 3


def test_the_adaptive_variance_is_the_filters_own():
    p = make(dict(ARM, **{'twist.covariance': True}))
    times = np.arange(60) * 0.01
    for t, q in zip(times.tolist(), quantised(motion(times, *SMOOTH)[0]).tolist()):
        p.joint_state(t, NAMES, q, [NAN] * 3)
    states = p.inputs.estimate_list
    assert p.inputs.r_dot_variance_list == [state[7] for state in states]
    assert all(0.0 < state[7] < 0.1 for state in states)
    assert p.inputs.estimator is AdaptiveKalman


def test_a_rollback_restores_the_estimator_state():
    tracker = InputTracker(build_config(ARM))
    for k in range(5):
        assert tracker.joint_state(0.01 * k, NAMES, [0.1 * k, 0.0, 0.0], [NAN] * 3) is None
    before, variances = tracker.estimate_list, tracker.r_dot_variance_list
    assert tracker.joint_state(0.05, NAMES, [0.9, 0.0, 0.0], [NAN] * 3) is None
    assert tracker.estimate_list is not before
    tracker.rollback()
    assert tracker.estimate_list is before and tracker.r_dot_variance_list is variances


def test_an_unknown_estimator_is_refused_naming_the_parameter():
    with pytest.raises(ValueError) as error:
        build_config(dict(ARM, **{'joint_states.velocity_estimator': 'kalman'}))
    assert str(error.value) == ("joint_states.velocity_estimator = 'kalman': must be one of "
                                'adaptive_kalman, finite_difference')

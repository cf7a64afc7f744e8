"""
The joint-rate estimators on analytic motions, against a matrix-form Kalman filter and the truth.

The adaptive filter's predict/update is held to the textbook matrix form
(F P F^T + Q, K = P H^T / S) written with numpy here; its accuracy to exact
rates of analytic motions (ramps, parabolas, sinusoids quantised to 4096
counts per turn at 100 Hz), its restarts and its variance to the errors it
actually makes.
"""

import math

import numpy as np
from planar_kinematics.core.rate_estimators import (AdaptiveKalman, ESTIMATORS,
                                                    FiniteDifference, POSITION_VARIANCE)
import pytest

COUNT = 2.0 * math.pi / 4096


def run(estimator, times, z):
    """Return (rates, variances, states) of one joint from its second sample on."""
    state, rates, variances, states = None, [], [], []
    for k in range(1, len(times)):
        state, rate, variance = estimator.step(state, times[k], z[k], times[k - 1], z[k - 1])
        rates.append(rate)
        variances.append(variance)
        states.append(state)
    return np.array(rates), np.array(variances), states


def sinusoids(times, frequencies, amplitudes, phase=0.3):
    """Return positions and rates of a sum of sinusoids."""
    w = 2.0 * math.pi * np.array(frequencies)
    angle = np.outer(times, w) + phase * np.arange(1, len(w) + 1)
    return (np.sin(angle) @ amplitudes, (w * np.cos(angle)) @ amplitudes)


def quantised(z):
    return np.round(np.asarray(z) / COUNT) * COUNT


def test_the_table_names_each_kind_once():
    assert ESTIMATORS == {'adaptive_kalman': AdaptiveKalman,
                          'finite_difference': FiniteDifference}


def test_finite_difference_is_the_backward_difference_with_its_quantisation_variance():
    state, rate, variance = FiniteDifference.step(None, 2.5, 0.75, 2.0, 0.5)
    assert state is None and rate == (0.75 - 0.5) / 0.5
    assert variance == pytest.approx(2.0 * (2.0 * math.pi / 4096) ** 2 / 12.0 / 0.25, rel=1e-15)


def test_one_step_is_the_matrix_form_kalman_filter():
    rng = np.random.default_rng(4)
    times = np.cumsum(rng.uniform(0.004, 0.016, 60))
    z = quantised(0.4 * np.sin(3.0 * times))
    _, _, states = run(AdaptiveKalman, times, z)
    for k in range(5, 59):
        before, after = states[k - 1], states[k]
        dt = times[k + 1] - times[k]
        x = np.array(before[1:4])
        p00, p01, p02, p11, p12, p22 = before[4:10]
        P = np.array([[p00, p01, p02], [p01, p11, p12], [p02, p12, p22]])
        R = POSITION_VARIANCE * before[11]
        q = math.exp(before[10]) * R
        F = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        Q = q * np.array([[dt ** 5 / 20, dt ** 4 / 8, dt ** 3 / 6],
                          [dt ** 4 / 8, dt ** 3 / 3, dt ** 2 / 2],
                          [dt ** 3 / 6, dt ** 2 / 2, dt]])
        x, P = F @ x, F @ P @ F.T + Q
        H = np.array([1.0, 0.0, 0.0])
        S = H @ P @ H + R
        K = P @ H / S
        x = x + K * (z[k + 1] - H @ x)
        P = P - np.outer(K, H @ P)
        np.testing.assert_allclose(after[1:4], x, rtol=1e-9, atol=1e-12)
        a00, a01, a02, a11, a12, a22 = after[4:10]
        np.testing.assert_allclose([[a00, a01, a02], [a01, a11, a12], [a02, a12, a22]], P,
                                   rtol=1e-7, atol=1e-15 * np.abs(P).max())


def test_a_ramp_is_exact_and_a_parabola_is_tracked_without_lag():
    times = np.arange(200) * 0.01
    rates, _, _ = run(AdaptiveKalman, times, 0.3 + 1.25 * times)
    np.testing.assert_allclose(rates, 1.25, rtol=0, atol=1e-9)
    # Constant acceleration: the backward difference lags by a dt / 2, the filter not.
    a = 2.0
    rates, _, _ = run(AdaptiveKalman, times, 0.5 * a * times ** 2)
    late = rates[100:] - a * times[101:]
    assert np.abs(late).max() < 1e-6
    fd, _, _ = run(FiniteDifference, times, 0.5 * a * times ** 2)
    np.testing.assert_allclose(fd - a * times[1:], -a * 0.005, rtol=1e-6)


@pytest.mark.parametrize('motion, target', [
    (((0.3, 0.7, 1.1), (0.8, 0.3, 0.1)), 0.6),     # smooth
    (((3.0, 4.2, 5.1), (0.25, 0.1, 0.05)), 1.1),   # fast: several Hz
])
def test_rates_beat_the_finite_difference_on_quantised_encoders(motion, target):
    times = np.arange(2000) * 0.01
    r, r_dot = sinusoids(times, *motion)
    z = quantised(r)
    kalman, _, _ = run(AdaptiveKalman, times, z)
    fd, _, _ = run(FiniteDifference, times, z)
    ratio = math.sqrt(np.mean((kalman - r_dot[1:]) ** 2) / np.mean((fd - r_dot[1:]) ** 2))
    assert ratio <= target, ratio


def test_the_variance_is_that_of_the_errors_made():
    times = np.arange(3000) * 0.01
    r, r_dot = sinusoids(times, (0.3, 0.7, 1.1), (0.8, 0.3, 0.1))
    noise = np.random.default_rng(2).normal(scale=3 * COUNT, size=r.shape)
    for z in (quantised(r), quantised(r + noise)):
        rates, variances, _ = run(AdaptiveKalman, times, z)
        ratio = np.mean((rates - r_dot[1:])[200:] ** 2) / np.mean(variances[200:])
        assert 0.5 <= ratio <= 2.0, ratio


def test_a_long_gap_restarts_from_the_two_positions_around_it_a_short_one_is_bridged():
    times = list(np.arange(100) * 0.01)
    z = list(quantised(0.5 * np.sin(2.0 * np.array(times))))
    _, _, states = run(AdaptiveKalman, times, z)
    state = states[-1]
    # Two periods: the prediction bridges it (not the difference).
    t, position = times[-1] + 0.02, float(quantised(0.5 * math.sin(2.0 * (times[-1] + 0.02))))
    bridged, rate, _ = AdaptiveKalman.step(state, t, position, times[-1], z[-1])
    assert rate != (position - z[-1]) / 0.02
    assert abs(rate - math.cos(2.0 * t)) < 0.05
    # More than ten periods: the motion in between is unknown; start again, tuning kept.
    t = times[-1] + 0.5
    restarted, rate, variance = AdaptiveKalman.step(state, t, 0.2, times[-1], z[-1])
    assert rate == (0.2 - z[-1]) / 0.5
    R = POSITION_VARIANCE * state[11]
    assert variance == pytest.approx(2 * R / 0.25 + (0.5 * 10.0 * 0.5) ** 2)
    assert restarted[10:12] == state[10:12]
    # Out of date (the joint had its rates elsewhere since): a restart too.
    _, rate, _ = AdaptiveKalman.step(state, 7.0, 0.3, 6.9, 0.25)
    assert rate == pytest.approx((0.3 - 0.25) / 0.1, rel=1e-12)


def test_irregular_stamps_are_followed():
    rng = np.random.default_rng(7)
    times = np.cumsum(rng.uniform(0.005, 0.015, 2000))
    r, r_dot = sinusoids(times, (0.3, 0.7, 1.1), (0.8, 0.3, 0.1))
    z = quantised(r)
    kalman, _, _ = run(AdaptiveKalman, times, z)
    fd, _, _ = run(FiniteDifference, times, z)
    assert np.all(np.isfinite(kalman))
    ratio = math.sqrt(np.mean((kalman - r_dot[1:]) ** 2) / np.mean((fd - r_dot[1:]) ** 2))
    assert ratio <= 0.6, ratio


def test_a_still_joint_and_a_sudden_start_stay_finite_and_follow():
    times = np.arange(1500) * 0.01
    r = np.where(times < 5.0, 0.1, 0.1 + 0.3 * np.sin(2 * math.pi * 4.0 * (times - 5.0)))
    r_dot = np.where(times < 5.0, 0.0, 0.3 * 2 * math.pi * 4.0
                     * np.cos(2 * math.pi * 4.0 * (times - 5.0)))
    rates, variances, _ = run(AdaptiveKalman, times, quantised(r))
    assert np.all(np.isfinite(rates)) and np.all(variances >= 0.0)
    assert np.abs(rates[:490]).max() < 1e-9          # still: exactly zero
    # Within a second of the start it follows the 4 Hz motion as well as the difference.
    fd, _, _ = run(FiniteDifference, times, quantised(r))
    after = slice(600, None)
    assert np.mean((rates - r_dot[1:])[after] ** 2) <= np.mean((fd - r_dot[1:])[after] ** 2)


def test_hostile_stamps_and_positions_give_finite_rates_and_variances():
    # Intervals from a nanosecond to an hour, positions from still to wild, in any order.
    rng = np.random.default_rng(11)
    for _ in range(20):
        steps = 10.0 ** rng.uniform(-9, 3.5, 400)
        times = 1e6 + np.cumsum(steps)
        wild = rng.normal(scale=10.0 ** rng.uniform(-6, 3), size=400)
        z = np.where(rng.random(400) < 0.5, 0.3, wild)
        rates, variances, states = run(AdaptiveKalman, times, z)
        assert np.all(np.isfinite(rates)) and np.all(np.isfinite(variances))
        assert np.all(variances >= 0.0)
        assert all(np.all(np.isfinite(state[1:])) for state in states)

"""
Joint rates estimated from stamped positions: one class per kind (joint_states.velocity_estimator).

Each estimator follows one joint.  ``step(state, t, z, t_prev, z_prev)`` takes
the joint's position z at t seconds, its previous accepted position z_prev at
t_prev < t and the state the estimator returned last for this joint (None at
first); it returns ``(state, rate, variance)``: the rate at t (causal: no
later sample is waited for), its variance, and the state to hand back with the
next position.  A state is an immutable tuple, so that a caller can roll a
message back by keeping the old reference.  A state whose time is not t_prev
(the joint got its rates elsewhere since, or its inputs were forgotten) is
out of date: the estimator restarts from (t_prev, z_prev).

Units are those of the joint (rad or m) and seconds.  The position noise is
taken as the quantisation of an encoder of :data:`COUNTS_PER_TURN` counts per
turn, variance q^2 / 12 (:data:`POSITION_VARIANCE`), as the starting point
of the adaptive filter.
"""

import math

COUNTS_PER_TURN = 4096
POSITION_VARIANCE = (2.0 * math.pi / COUNTS_PER_TURN) ** 2 / 12.0   # rad^2
ACCELERATION_PRIOR = 10.0   # rad/s^2: the standard deviation of a restart's acceleration


class FiniteDifference:
    """
    The backward difference (z - z_prev) / (t - t_prev), the rate half a step back.

    Its variance is that of the quantisation alone, 2 q^2 / 12 / dt^2: the lag
    of half a step (an error of about acceleration dt / 2) is not in it.
    """

    name = 'finite_difference'

    @staticmethod
    def step(state, t, z, t_prev, z_prev):
        """Return (None, the backward difference, its quantisation variance)."""
        dt = t - t_prev
        return None, (z - z_prev) / dt, 2.0 * POSITION_VARIANCE / (dt * dt)


class AdaptiveKalman:
    """
    A Kalman filter of (position, rate, acceleration) on a white-jerk model, self-tuning.

    The model: the acceleration is a random walk driven by white jerk of
    intensity q (rad^2/s^5), the positions are measured with noise of variance
    R.  Over an interval dt the state moves by F = [[1, dt, dt^2/2], [0, 1, dt],
    [0, 0, 1]] and its covariance grows by q [[dt^5/20, dt^4/8, dt^3/6],
    [dt^4/8, dt^3/3, dt^2/2], [dt^3/6, dt^2/2, dt]] (the exact discretisation,
    so irregular stamps are handled as they come).  The rate is the filtered
    one at t, without the finite difference's lag of half a step.

    Two quantities tune themselves from the normalised innovations u = (z -
    predicted z) / sqrt(S), which are white with unit variance when the model
    fits:

    - the ratio q / R sets the bandwidth: innovations correlated from one
      sample to the next mean that the filter lags the motion (more q) and
      anti-correlated ones that it chases the noise (less q), so the log of the
      ratio moves by :data:`RATIO_RATE` times u_k u_{k-1}.  Slow motion gets
      a narrow filter, fast motion (several Hz) a wide one.
    - R is scaled by the innovations' energy: its log moves by
      :data:`NOISE_RATE` times (u^2 - 1), so that a noisier encoder than
      :data:`POSITION_VARIANCE` is smoothed more and the variance (the
      filter's P of the rate) stays calibrated.

    Restarts: at a joint's second position, after an interval longer than
    :data:`RESET_PERIODS` times its usual one (a gap: the motion in between is
    unknown; shorter gaps are bridged by the prediction, whose variance grows
    over them) and when its state is out of date, the state restarts from the
    two positions: the backward difference, zero acceleration
    (:data:`ACCELERATION_PRIOR`).  The tuning it learnt is kept; it starts
    afresh only with the joint (state None).

    A state is (t, x, v, a, p00, p01, p02, p11, p12, p22, log ratio, noise
    scale, previous u, period).
    """

    name = 'adaptive_kalman'
    RATIO = 1e3 / POSITION_VARIANCE      # 1/s^5: the starting q / R (q = 1e3 rad^2/s^5)
    RATIO_RANGE = (math.log(RATIO * 1e-5), math.log(RATIO * 1e5))
    RATIO_RATE = 0.1
    NOISE_RATE = 0.02
    NOISE_RANGE = (1e-4, 1e6)            # bounds of R / POSITION_VARIANCE
    RESET_PERIODS = 10.0

    @classmethod
    def step(cls, state, t, z, t_prev, z_prev):
        """Return (state, rate at t, its variance) after the position z at t."""
        dt = t - t_prev
        if state is None:
            return cls._restart(t, z, dt, z_prev, math.log(cls.RATIO), 1.0, dt)
        (t_state, x, v, a, p00, p01, p02, p11, p12, p22,
         log_ratio, scale, u_prev, period) = state
        if t_state != t_prev or dt > cls.RESET_PERIODS * period:
            return cls._restart(t, z, dt, z_prev, log_ratio, scale, min(dt, period))
        R = POSITION_VARIANCE * scale
        q = math.exp(log_ratio) * R
        # Predict: F P F^T + Q, written out for the symmetric 3 x 3 P (products, not
        # powers or min/max calls: this runs per joint and message).
        dt2 = dt * dt
        c = 0.5 * dt2
        q1 = q * dt
        q3 = q1 * dt2
        b01 = p01 + dt * p11 + c * p12
        b02 = p02 + dt * p12 + c * p22
        p00 = p00 + dt * p01 + c * p02 + dt * b01 + c * b02 + q3 * dt2 / 20.0
        p01 = b01 + dt * b02 + q3 * dt / 8.0
        p02 = b02 + q3 / 6.0
        p11 = p11 + 2.0 * dt * p12 + dt2 * p22 + q3 / 3.0
        p12 = p12 + dt * p22 + q * c
        p22 = p22 + q1
        x, v = x + dt * v + c * a, v + dt * a
        # Update with the position: P - k P[0, :] with the gain k = P[:, 0] / S.
        S = p00 + R
        nu = z - x
        k0, k1, k2 = p00 / S, p01 / S, p02 / S
        x, v, a = x + k0 * nu, v + k1 * nu, a + k2 * nu
        p11, p12, p22 = p11 - k1 * p01, p12 - k1 * p02, p22 - k2 * p02
        p00, p01, p02 = p00 - k0 * p00, p01 - k0 * p01, p02 - k0 * p02
        u = nu / math.sqrt(S)
        correlation = u * u_prev
        correlation = 3.0 if correlation > 3.0 else -3.0 if correlation < -3.0 else correlation
        log_ratio += cls.RATIO_RATE * correlation
        low, high = cls.RATIO_RANGE
        log_ratio = high if log_ratio > high else low if log_ratio < low else log_ratio
        energy = u * u - 1.0
        scale *= math.exp(cls.NOISE_RATE * (30.0 if energy > 30.0 else energy))
        low, high = cls.NOISE_RANGE
        scale = high if scale > high else low if scale < low else scale
        # The usual interval: shrinks at once, grows slowly (a gap is not a new period).
        period = dt if dt < period else period + 0.1 * (dt - period)
        return ((t, x, v, a, p00, p01, p02, p11, p12, p22, log_ratio, scale, u, period),
                v, p11 if p11 > 0.0 else 0.0)

    @staticmethod
    def _restart(t, z, dt, z_prev, log_ratio, scale, period):
        """Return the state of a backward difference over dt, zero acceleration."""
        R = POSITION_VARIANCE * scale
        v = (z - z_prev) / dt
        # The difference is the rate half a step back: off by a dt / 2 (a ~ ACCELERATION_PRIOR).
        p11 = 2.0 * R / (dt * dt) + (0.5 * ACCELERATION_PRIOR * dt) ** 2
        A = ACCELERATION_PRIOR ** 2
        return ((t, z, v, 0.0, R, R / dt, 0.0, p11, 0.5 * dt * A, A, log_ratio, scale, 0.0,
                 period), v, p11)


ESTIMATORS = {kind.name: kind for kind in (AdaptiveKalman, FiniteDifference)}
DEFAULT = AdaptiveKalman.name

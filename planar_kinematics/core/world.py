"""
The world frame: the reconstruction equation, odometry of beta, velocity representations.

(The node's world-frame outputs of one update are assembled from these in
:mod:`planar_kinematics.pipeline.runtime.world_outputs`.)

Frames: W is the world frame (``odometry.world_frame``), beta the body frame and
p any frame on the chain.  ``g`` is beta's pose in W, ``p_beta`` the pose of p
relative to beta (the notes' p_{,beta} = beta^-1 p), so p's world pose is g p_beta.

Odometry integrates the reconstruction equation g_dot = T_e L_g xi_beta with a
zero-order hold on the body velocity: the xi_beta of the update at stamp t_k is
held until the next stamp t_{k+1}, and a constant body velocity follows a
one-parameter subgroup, so over the interval the motion is exactly

    g_{k+1} = g_k exp(xi_beta,k (t_{k+1} - t_k))      (not an Euler step).

Representations of the velocity of a frame p whose pose in a reference frame R
is g_p (Hatton & Choset, ch. 2):

- ``body``: xi_p = T_{g_p} L_{g_p^-1} g_p_dot, in p's own frame (the core's output);
- ``spatial``: xi^s = T_{g_p} R_{g_p^-1} g_p_dot = Ad_{g_p} xi_p, in R;
- ``world_aligned``: g_p_dot = T_e L_{g_p} xi_p = (x_dot, y_dot, theta_dot), the
  velocity of p's origin in R's axes.

R is W when odometry runs, otherwise the frame fixed in the world that coincides
with beta at this instant (beta's own motion is not subtracted: beta's spatial and
world-aligned velocities are then its body velocity).  Jacobians are always the
body-velocity Jacobians of :meth:`Chain.jacobians` and :meth:`BodyFrame.jacobian`.
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import LinkFrames
from planar_kinematics.core.errors import ChainError

BODY = 'body'
SPATIAL = 'spatial'
WORLD_ALIGNED = 'world_aligned'
REPRESENTATIONS = (BODY, SPATIAL, WORLD_ALIGNED)


def integrate(g, xi, dt):
    """
    Return g exp(xi dt): the pose reached from g with body velocity xi held for dt.

    :param g: poses ``(..., 3)``
    :param xi: body velocities ``(..., 3)``
    :param dt: durations in seconds ``(...)``
    :return: poses ``(..., 3)``
    """
    xi = np.asarray(xi, dtype=float)
    return se2.compose(g, se2.exp(xi * np.asarray(dt, dtype=float)[..., None]))


def integrate_path(g_0, xi, dt):
    """
    Return the poses g_0, g_1, ... reached by :func:`integrate` step after step.

    g_{k+1} = g_k exp(xi_k dt_k): the reconstruction equation over a sampled path,
    each step's velocity held over its interval (a zero-order hold, or the
    midpoint rule when xi_k is taken at the interval's middle).

    :param g_0: the first pose ``(3,)``
    :param xi: body velocities ``(K, 3)``
    :param dt: durations ``(K,)``
    :return: poses ``(K + 1, 3)``
    """
    steps = integrate(np.zeros(3), xi, dt)                  # exp(xi_k dt_k), all at once
    g = np.empty((len(steps) + 1, 3))
    g[0] = g_0
    for k, step in enumerate(steps):
        g[k + 1] = se2.compose(g[k], step)
    return g


class Odometry:
    """
    The pose of beta in the world frame, integrated update by update.

    ``pose`` is (x, y, theta) with theta wrapped to [-pi, pi]; ``stamp`` the last
    integrated stamp (None before the first one or after :meth:`reset`); ``xi``
    the body velocity held since then.
    """

    def __init__(self, pose=(0.0, 0.0, 0.0)):
        """
        Start at a pose, waiting for a first stamp.

        :param pose: initial pose of beta in the world frame
        """
        self.pose = np.array(pose, dtype=float)
        self.stamp = None
        self.xi = None

    def step(self, t, xi):
        """
        Integrate up to stamp t, then hold xi; return None or why t was skipped.

        The first stamp (and the first after a reset) only starts the
        integration.  A stamp that is not after the last one, or a non-finite
        stamp or velocity, is skipped: the state is as if it never came.  An
        interval whose integration overflows is skipped and the integration
        restarts at t from the last pose (else every later stamp would overflow).

        :param t: the update's time in seconds
        :param xi: beta's body velocity (v_x, v_y, omega) at t
        :return: None, or the reason the update was skipped
        """
        t = float(t)
        xi = np.array(xi, dtype=float)
        if not math.isfinite(t):
            return f'stamp {t} is not finite: skipped'
        if not np.all(np.isfinite(xi)):
            return f'non-finite body velocity {tuple(xi.tolist())}: skipped'
        if self.stamp is not None:
            if t <= self.stamp:
                how = 'repeats' if t == self.stamp else 'is before'
                return f'stamp {t:.9f} s {how} the last integrated one {self.stamp:.9f} s: skipped'
            with np.errstate(all='ignore'):
                pose = integrate(self.pose, self.xi, t - self.stamp)
            if not np.all(np.isfinite(pose)):
                # The held velocity over this interval overflows: later stamps would
                # too, so skip the interval and restart the integration here.
                held, dt = tuple(self.xi.tolist()), t - self.stamp
                self.stamp, self.xi = t, xi
                return (f'integrating {held} over {dt:.9g} s overflows: interval skipped, '
                        'the integration restarts at this stamp')
            # Wrap so that theta stays small however long the robot turns.
            pose[2] = math.remainder(pose[2], 2.0 * math.pi)
            self.pose = pose
        self.stamp, self.xi = t, xi
        return None

    def reset(self):
        """Return to the identity and forget the last stamp: the next step starts afresh."""
        self.pose = np.zeros(3)
        self.stamp = None
        self.xi = None


def representation(kind, g, xi):
    """
    Return body velocities xi of frames at poses g in the representation ``kind``.

    :param kind: ``'body'`` (xi itself), ``'spatial'`` (Ad_g xi) or
        ``'world_aligned'`` (T_e L_g xi = g_dot)
    :param g: poses of the frames in the reference frame ``(..., 3)``
    :param xi: their body velocities ``(..., 3)``
    :return: ``(..., 3)``
    """
    xi = np.asarray(xi, dtype=float)
    if kind == BODY:
        return xi.copy()
    if kind == SPATIAL:
        return se2.Ad_apply(g, xi)
    if kind == WORLD_ALIGNED:
        return np.einsum('...ij,...j->...i', se2.T_eL_g(g), xi)
    raise ChainError(f'representation {kind!r}: must be one of {", ".join(REPRESENTATIONS)}')


def poses_in_beta(body_frame, r):
    """
    Return the pose of every link frame relative to beta: p_beta = beta^-1 p.

    :param body_frame: the :class:`~planar_kinematics.core.body_frame.BodyFrame`
    :param r: joint values ``(..., n)``
    :return: :class:`~planar_kinematics.core.chain.LinkFrames` of poses ``(..., N, 3)``
    """
    frames = body_frame.chain.forward_kinematics(r)
    beta = body_frame.beta(r)[..., None, :]
    return LinkFrames(*(se2.relative(p, beta) for p in frames))


def jacobian_columns(chain):
    """
    Return a label per Jacobian column, in chain.py's column order.

    Mobile: ``xi_b.v_x, xi_b.v_y, xi_b.omega`` (the base link's medial frame
    g_b), then the joint names; fixed: the joint names.

    :param chain: the :class:`~planar_kinematics.core.chain.Chain`
    :return: list of ``chain.n_columns`` strings
    """
    base = ['xi_b.v_x', 'xi_b.v_y', 'xi_b.omega'] if chain.mobile else []
    return base + list(chain.joint_names)

"""
World-frame outputs: odometry of beta, poses relative to beta, velocity representations.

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

from collections import namedtuple
import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import LinkFrames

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
    raise ValueError(f'representation {kind!r}: must be one of {", ".join(REPRESENTATIONS)}')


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


def poses_in_beta_of(body_frame, r):
    """
    Return :func:`poses_in_beta` of one configuration in plain Python (the per-message path).

    From :meth:`Chain.propagate`'s medial headings e_i and positions z_i
    (complex) and beta's (z_beta, theta_beta): g_i relative to beta is
    ((z_i - z_beta) e^{-i theta_beta}, theta_i - theta_beta), and f_i, h_i are
    -+ l_i/2 along e_i.  About twenty times cheaper than the numpy path for one
    configuration; angles are not wrapped.

    :param body_frame: the :class:`~planar_kinematics.core.body_frame.BodyFrame`
    :param r: joint values, n floats
    :return: :class:`~planar_kinematics.core.chain.LinkFrames` of lists of (x, y, theta) per link
    """
    chain = body_frame.chain
    rest = [0.0] * len(r)
    state = chain.propagate(r, rest)
    e, z, theta = state[:3]
    z_beta, theta_beta, _, _ = body_frame._beta_of_state(state, r, rest)
    to_beta = complex(math.cos(theta_beta), -math.sin(theta_beta))
    frames = []
    for sign in (-1.0, 0.0, 1.0):
        points = []
        for e_i, z_i, theta_i, half in zip(e, z, theta, chain.kernels.half_list):
            p = (z_i + sign * half * e_i - z_beta) * to_beta
            points.append((p.real, p.imag, theta_i - theta_beta))
        frames.append(points)
    return LinkFrames(*frames)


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


def enabled(config):
    """Return True when a config asks for any world-frame output."""
    return (config.odometry_enabled or config.publish_link_poses or config.publish_markers
            or config.publish_jacobians or config.representation != BODY)


Update = namedtuple('Update', ['skipped', 'pose', 'xi_beta', 'links_beta', 'links_world',
                               'twists', 'jacobians'])
Update.__doc__ = """\
What one update gives in the world frame; a field not asked for is None.

``skipped``: why the odometry skipped this stamp, else None; ``pose``: beta in
W (3,) after the update; ``xi_beta``: beta's body velocity (3,); ``links_beta``,
``links_world``: every link's medial frame (N, 3) relative to beta / in W;
``twists``: (LinkFrames of (N, 3), beta (3,)) in publish.representation, None for
``body`` (publish the body velocities as they are) and for a skipped stamp;
``jacobians``: (LinkFrames of (N, 3, c), J_beta (3, c)), body velocities.
"""


class WorldOutputs:
    """The world-frame outputs of one config, with the odometry state they need."""

    def __init__(self, config, previous=None):
        """
        Start, keeping the integrated pose of ``previous`` while odometry stays on.

        The pose is kept even when the new config changes the chain or the body
        frame (it is then the old beta's pose): reset the odometry after such a
        change if the difference matters.

        :param config: :class:`~planar_kinematics.pipeline.parameters.Config`
        :param previous: the :class:`WorldOutputs` of an earlier config, or None
        """
        self.config = config
        self.odometry = None
        if config.odometry_enabled:
            kept = previous.odometry if previous is not None else None
            self.odometry = kept if kept is not None else Odometry()

    def update(self, t, r, xi_links, xi_beta):
        """
        Step the odometry and compute the world-frame outputs of one update.

        :param t: the update's time in seconds
        :param r: joint values ``(n,)``
        :param xi_links: :class:`LinkFrames` of body velocities ``(N, 3)`` (None
            for points not published), as from ``body_velocities``
        :param xi_beta: beta's body velocity ``(3,)``
        :return: :class:`Update`
        """
        config = self.config
        xi_beta = np.array(xi_beta, dtype=float)
        skipped = pose = None
        if self.odometry is not None:
            skipped = self.odometry.step(t, xi_beta)
            if skipped is None:
                pose = self.odometry.pose.copy()
        kind = config.representation
        drawn = config.publish_link_poses or config.publish_markers
        frames = poses_in_beta(config.body_frame, r) if drawn or kind != BODY else None
        links_beta = frames.g if drawn else None
        links_world = None
        if config.publish_link_poses and pose is not None:
            links_world = se2.compose(pose, frames.g)
        twists = None
        if kind != BODY and skipped is None:
            # The reference frame: W with odometry, else beta now (beta_beta = e).
            reference = np.zeros(3) if pose is None else pose
            links = LinkFrames(*(
                None if xi is None else representation(kind, se2.compose(reference, p), xi)
                for p, xi in zip(frames, xi_links)))
            twists = (links, representation(kind, reference, xi_beta))
        jacobians = None
        if config.publish_jacobians:
            jacobians = (config.chain.jacobians(r), config.body_frame.jacobian(r))
        return Update(skipped, pose, xi_beta, links_beta, links_world, twists, jacobians)

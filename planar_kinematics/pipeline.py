"""
One update without rclpy: the node's per-message computation, messages in, twists out.

:class:`~planar_kinematics.node.KinematicsNode` and the offline tools (bag and
plot) both run it, so they answer an input stream the same way, to the bit:
:class:`~planar_kinematics.inputs.InputTracker` takes the message, a mobile
chain needs a fresh twist, :meth:`~planar_kinematics.body_frame.BodyFrame.update`
computes the twists (the single-configuration path, plain Python floats ready
for messages) and, when the config enables them,
:class:`~planar_kinematics.world.WorldOutputs` adds odometry, poses, Jacobians
and re-expresses the twists for ``publish.representation``.
"""

from collections import namedtuple
import math

import numpy as np
from planar_kinematics import covariance, world
from planar_kinematics.chain import LinkFrames, POINTS
from planar_kinematics.covariance import planar_block
from planar_kinematics.inputs import Dropped, InputTracker

PUBLISHED = 'published'
DROPPED = 'dropped'         # the JointState itself was bad
WAITING = 'waiting'         # some chain joint has no position or rate yet
STALE = 'stale'             # mobile chain without a fresh body twist
SKIPPED = 'skipped'         # the odometry skipped the stamp: no re-expressed twists
NON_FINITE = 'non_finite'   # the kinematics gave inf or nan

Update = namedtuple('Update', ['outcome', 'reason', 'links', 'beta', 'world', 'poses',
                               'covariances'], defaults=(None,))
Update.__doc__ = (
    'The outcome of one JointState.  When published: ``links`` a LinkFrames of lists of '
    '(v_x, v_y, omega) per link (None for points not published), ``beta`` the (v_x, v_y, '
    'omega) of beta, ``world`` the world.Update or None, ``poses`` (publish.aggregate) a '
    'LinkFrames of (N, 3) poses relative to beta or None, ``covariances`` (twist.covariance) '
    'a Covariances or None.  Otherwise a ``reason`` (its ``kind``, where it has one, names '
    'the problem).')
Covariances = namedtuple('Covariances', ['links', 'beta', 'sigma_links', 'sigma_beta'])
Covariances.__doc__ = (
    'Body velocities and their covariances (twist.covariance): ``links`` a LinkFrames of '
    'lists of (v_x, v_y, omega) (None for points not published), ``beta`` that of beta, '
    '``sigma_links`` a LinkFrames of (N, 3, 3) arrays, ``sigma_beta`` (3, 3).')
_NOTHING = (None, None, None, None)   # links, beta, world, poses of an update not published


def _finite(links, beta):
    return all(math.isfinite(v) for v in beta) and all(
        math.isfinite(v) for twists in links if twists is not None
        for twist in twists for v in twist)


def _signed(flipped, names, positions, velocities):
    """Return positions and velocities negated for the joints in flipped."""
    def sign(values):
        if len(values) != len(names):
            return values   # the tracker drops the message and says why
        return [-v if name in flipped else v for name, v in zip(names, values)]
    return sign(positions), sign(velocities)


class Pipeline:
    """The input state of one config and the computation of each update."""

    def __init__(self, config, previous=None):
        """
        Start with no inputs, or with what ``previous`` knew of same-named joints.

        :param config: :class:`~planar_kinematics.parameters.Config`
        :param previous: the :class:`Pipeline` of an earlier config, or None
        """
        self.config = config
        # URDF joints about -z (or along -x): the chain's alpha is -q.
        self._flipped = frozenset(name for name, sign in zip(config.chain.joint_names,
                                                             config.joint_signs) if sign < 0.0)
        self.inputs = InputTracker(config, None if previous is None else previous.inputs)
        # The planar covariance of the latest accepted body twist (twist.covariance).
        self.sigma_xi = np.zeros((3, 3)) if previous is None else previous.sigma_xi
        self.world = None
        if world.enabled(config):
            self.world = world.WorldOutputs(config, None if previous is None else previous.world)

    def body_twist(self, t, xi, covariance=None):
        """
        Take one body twist (v_x, v_y, omega) at t seconds; return None or why dropped.

        :param covariance: with twist.covariance, the message's row-major 6 x 6
            covariance (36 numbers), of which the (x, y, yaw) block is used
        """
        sigma = None
        if self.config.twist_covariance and covariance is not None:
            sigma = planar_block(covariance) if len(covariance) == 36 else None
            if sigma is None or not np.all(np.isfinite(sigma)):
                return Dropped('covariance', 'twist covariance must be 36 finite numbers; the '
                                             'previous twist stays in use')
            if np.any(np.diag(sigma) < 0.0):
                return Dropped('covariance', f'negative variance in the twist covariance '
                                             f'(x, y, yaw) diagonal {np.diag(sigma).tolist()}; '
                                             'the previous twist stays in use')
        reason = self.inputs.body_twist(t, xi)
        if reason is None and sigma is not None:
            self.sigma_xi = sigma
        return reason

    def joint_state(self, t, names, positions, velocities):
        """
        Take one JointState at t seconds and return what to publish.

        :param names: joint names
        :param positions: one per name
        :param velocities: one per name, or empty
        :return: :class:`Update`
        """
        config, inputs = self.config, self.inputs
        if self._flipped:
            positions, velocities = _signed(self._flipped, names, positions, velocities)
        reason = inputs.joint_state(t, names, positions, velocities)
        if reason is not None:
            return Update(DROPPED, reason, *_NOTHING)
        if not inputs.complete:
            return Update(WAITING, f'waiting for joint_states of {inputs.missing()}', *_NOTHING)
        xi = (0.0, 0.0, 0.0)
        if config.chain.mobile:
            xi = inputs.twist_at(t)
            if xi is None:
                return Update(STALE, f'no body_twist within twist.timeout = '
                                     f'{config.twist_timeout} s', *_NOTHING)
            xi = xi.tolist()
        r = inputs.r.tolist()
        points, beta = config.body_frame.update(r, inputs.r_dot.tolist(), xi,
                                                config.input_frame, config.publish_frames)
        links = LinkFrames(*(points.get(point) for point in POINTS))
        if not _finite(links, beta):
            inputs.rollback()   # dropped whole: the next message starts from before it
            return Update(NON_FINITE, 'the kinematics gave a non-finite result', *_NOTHING)
        covariances = None
        if config.twist_covariance:
            covariances = self._covariances(t, r, links, beta)
            if covariances is None:
                inputs.rollback()
                return Update(NON_FINITE, 'the twist covariance propagation gave a non-finite '
                                          'result', *_NOTHING)
        update = None
        if self.world is not None:
            update = self.world.update(
                t, inputs.r, LinkFrames(*(None if x is None else np.array(x) for x in links)),
                np.array(beta))
            if config.representation != world.BODY:
                if update.twists is None:
                    return Update(SKIPPED, f'odometry: {update.skipped}', None, None, update,
                                  None)
                xi_links, xi_beta = update.twists
                links = LinkFrames(*(None if x is None else x.tolist() for x in xi_links))
                beta = xi_beta.tolist()
        poses = world.poses_in_beta(config.body_frame, inputs.r) if config.publish_aggregate \
            else None
        return Update(PUBLISHED, None, links, beta, update, poses, covariances)

    def _covariances(self, t, r, links, beta):
        """Return the :class:`Covariances` of one update, or None if not all finite."""
        config, inputs = self.config, self.inputs
        fresh = inputs.xi is not None and abs(t - inputs.xi_time) <= config.twist_timeout
        # A twist assumed zero (twist.assume_zero) is taken as exact.
        sigma_xi = self.sigma_xi if fresh else np.zeros((3, 3))
        with np.errstate(over='ignore', invalid='ignore'):
            sigma_links, sigma_beta = covariance.covariances(
                config.body_frame, r, sigma_xi, config.velocity_variance, config.input_frame,
                config.publish_frames)
        if not (np.all(np.isfinite(sigma_beta)) and all(
                np.all(np.isfinite(x)) for x in sigma_links if x is not None)):
            return None
        return Covariances(links, beta, sigma_links, sigma_beta)


def frame_ids(config):
    """
    Return the header frame id of ``link_twists/<frame>`` and of ``body_frame/twist``.

    As the node sets them: the frame itself (with frame_prefix) for body
    velocities; for another representation, the reference frame (the odometry's
    world frame, else beta).

    :return: (dict link frame name -> frame id, beta's frame id)
    """
    prefix = config.frame_prefix
    beta = prefix + config.body_frame_name
    links = {frame: prefix + frame for _, _, frame in config.link_topics()}
    if config.representation != world.BODY:
        reference = config.world_frame if config.odometry_enabled else beta
        return dict.fromkeys(links, reference), reference
    return links, beta

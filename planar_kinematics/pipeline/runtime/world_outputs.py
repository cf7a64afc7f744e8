"""
The world-frame outputs of one update: odometry, link poses, representations, Jacobians.

Assembled from the update's :class:`~planar_kinematics.core.state.KinematicState`
(nothing is propagated again) with the equations of
:mod:`planar_kinematics.core.world` (the odometry's reconstruction equation and
the velocity representations) and :mod:`planar_kinematics.core.covariance` (the
body-velocity Jacobians A_p = Ad_p^-1 [I S_i]).  Frames as in core/world.py: W
the world frame, beta the body frame, ``g`` beta's pose in W.
"""

from collections import namedtuple

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import LinkFrames, POINTS
from planar_kinematics.core.covariance import linear_maps
from planar_kinematics.core.world import BODY, Odometry, representation


def enabled(config):
    """Return True when a config asks for any world-frame output."""
    return (config.odometry.enabled or config.publish.link_poses or config.publish.markers
            or config.publish.jacobians or config.publish.representation != BODY)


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

        :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
        :param previous: the :class:`WorldOutputs` of an earlier config, or None
        """
        self.config = config
        self.odometry = None
        if config.odometry.enabled:
            kept = previous.odometry if previous is not None else None
            self.odometry = kept if kept is not None else Odometry()

    def update(self, t, state, poses=None):
        """
        Step the odometry and compute the world-frame outputs of one update.

        :param t: the update's time in seconds
        :param state: the update's :class:`~planar_kinematics.core.state.KinematicState`
            (beta set, body velocities as published in ``body``)
        :param poses: the state's :meth:`poses_in_beta`, if already computed
        :return: :class:`Update`
        """
        config = self.config
        v, w = state.xi_beta()
        xi_beta = np.array([v.real, v.imag, w])
        skipped = pose = None
        if self.odometry is not None:
            skipped = self.odometry.step(t, xi_beta)
            if skipped is None:
                pose = self.odometry.pose.copy()
        kind = config.publish.representation
        drawn = config.publish.link_poses or config.publish.markers
        frames = None
        if drawn or kind != BODY:
            poses = state.poses_in_beta() if poses is None else poses
            frames = LinkFrames(*(np.array(p) for p in poses))
        links_beta = frames.g if drawn else None
        links_world = None
        if config.publish.link_poses and pose is not None:
            links_world = se2.compose(pose, frames.g)
        twists = None
        if kind != BODY and skipped is None:
            # The reference frame: W with odometry, else beta now (beta_beta = e).
            reference = np.zeros(3) if pose is None else pose
            links = LinkFrames(*(
                representation(kind, se2.compose(reference, p), state.twist_array(point))
                if point in config.publish.frames else None
                for point, p in zip(POINTS, frames)))
            twists = (links, representation(kind, reference, xi_beta))
        jacobians = None
        if config.publish.jacobians:
            maps = linear_maps(config.body_frame.frame, state, 'base', config.publish.frames)
            jacobians = (maps.links, maps.beta)
        return Update(skipped, pose, xi_beta, links_beta, links_world, twists, jacobians)

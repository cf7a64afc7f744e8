"""
Kinematics of planar articulated robots on SE(2).

The core (:mod:`~planar_kinematics.core.se2`, :mod:`~planar_kinematics.core.chain`,
:mod:`~planar_kinematics.core.body_frame`) is pure numpy and never
imports rclpy; :mod:`planar_kinematics.ros.node` is the ROS 2 adapter.
"""

from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain, LinkFrames
from planar_kinematics.errors import PlanarKinematicsError

__all__ = ['BodyFrame', 'Chain', 'LinkFrames', 'PlanarKinematicsError', 'body_velocities']

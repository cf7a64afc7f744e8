"""
The ROS front end's errors: a node's command-line option refused.

What a node's constructor refuses is the pipeline's
:class:`~planar_kinematics.pipeline.errors.ConfigError` (or a lower layer's error);
:func:`~planar_kinematics.ros.runtime.run` turns every
:class:`~planar_kinematics.errors.PlanarKinematicsError` at start-up into one fatal
line, and anything else into an internal error with its traceback.
"""

from planar_kinematics.errors import PlanarKinematicsError


class RosError(PlanarKinematicsError):
    """An error of the ROS front end."""


class OptionError(RosError, ValueError):
    """A node's option before ``--ros-args`` refused (``--period`` alone, an unknown flag)."""

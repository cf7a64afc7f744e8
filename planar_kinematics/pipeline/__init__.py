"""
The per-message pipeline: parameters, input tracking, the update, health, URDF extraction.

Parameters in three modules: ``schema`` (name, type, default, meaning),
``parameters`` (``build_config``), ``params_file`` and ``ros_args`` (what rcl
reads); ``tables`` computes min_perturbation tables aside for the node.

Everything the node does except talking to ROS: imports core and locomotion, never rclpy.
Its errors (:mod:`~planar_kinematics.pipeline.errors`): ``ConfigError`` (a configuration
refused, whatever refused it), ``DescriptionError`` (a robot_description refused) and
``Rejected`` (a message not published, with its outcome and reason).
"""

from planar_kinematics.pipeline.errors import (ConfigError, DescriptionError, PipelineError,
                                               Rejected)

__all__ = ['ConfigError', 'DescriptionError', 'PipelineError', 'Rejected']

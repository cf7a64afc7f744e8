"""
The per-message pipeline: everything the node does except talking to ROS, never rclpy.

Split by job, each sub-package importing only those before it
(description < config < runtime):

- :mod:`~planar_kinematics.pipeline.description`: a URDF into a planar chain.
- :mod:`~planar_kinematics.pipeline.config`: both nodes' parameters, declared once and
  built into a ``Config``.
- :mod:`~planar_kinematics.pipeline.runtime`: the update per message, inputs, health, the
  configuration manager and the min_perturbation tables computed aside.
- :mod:`~planar_kinematics.pipeline.wire`: CDR bytes in and out (imports nothing of pipeline).

Its errors (:mod:`~planar_kinematics.pipeline.errors`, shared by the sub-packages):
``ConfigError`` (a configuration refused, whatever refused it), ``DescriptionError`` (a
robot_description refused) and ``Rejected`` (a message not published, with its outcome and
reason). The old module paths (``pipeline.parameters``, ``pipeline.schema``,
``pipeline.params_file``, ``pipeline.update``, ``pipeline.urdf``) still import, with a
DeprecationWarning (:mod:`~planar_kinematics.pipeline.moved`).
"""

from planar_kinematics.pipeline.errors import (ConfigError, DescriptionError, PipelineError,
                                               Rejected)

__all__ = ['ConfigError', 'DescriptionError', 'PipelineError', 'Rejected']

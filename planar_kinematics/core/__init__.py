"""
The core: SE(2), the chain, body frames, world integration, covariances, input bounds.

Pure numpy/scipy: nothing here imports rclpy, YAML or any layer above
(locomotion, pipeline, ros, offline).  Its errors (:mod:`~planar_kinematics.core.errors`):
``ChainError`` (a chain, body frame or input refused), ``OutsideGrid`` (a shape off a
table's grid) and ``UndefinedFrame`` (beta undefined at a shape).
"""

from planar_kinematics.core.errors import ChainError, CoreError, OutsideGrid, UndefinedFrame

__all__ = ['ChainError', 'CoreError', 'OutsideGrid', 'UndefinedFrame']

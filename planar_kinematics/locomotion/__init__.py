"""
Locomotion: local connections of the physics models, min-perturbation frames, gaits, swimming.

Imports only :mod:`planar_kinematics.core`; no rclpy.  Its errors
(:mod:`~planar_kinematics.locomotion.errors`): ``ModelError`` (a physics model, its
parameters or a connection table refused), ``SingularShape`` (the constraints do not
fix xi), and the core's ``OutsideGrid``.
"""

from planar_kinematics.locomotion.errors import (LocomotionError, ModelError, OutsideGrid,
                                                 SingularShape)

__all__ = ['LocomotionError', 'ModelError', 'OutsideGrid', 'SingularShape']

"""
Locomotion: local connections of the physics models, min-perturbation frames, gaits, swimming.

Imports only :mod:`planar_kinematics.core`; no rclpy.  Its errors
(:mod:`~planar_kinematics.locomotion.errors`): ``ModelError`` (a physics model, its
parameters or a connection table refused), ``ArgumentError`` (a library function's
argument, by its name), ``GaitError`` (a gait or gait file refused), ``SingularShape``
(the constraints do not fix xi), and the core's ``OutsideGrid``.
"""

from planar_kinematics.locomotion.errors import (ArgumentError, GaitError, LocomotionError,
                                                 ModelError, OutsideGrid, SingularShape)

__all__ = ['ArgumentError', 'GaitError', 'LocomotionError', 'ModelError', 'OutsideGrid',
           'SingularShape']

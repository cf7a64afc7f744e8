"""
Deprecated: the min-perturbation tables moved to a module of their own.

:mod:`planar_kinematics.pipeline.runtime.min_perturbation_tables`.
"""

from planar_kinematics.pipeline.moved import moved

moved(__name__, 'planar_kinematics.pipeline.runtime.min_perturbation_tables')

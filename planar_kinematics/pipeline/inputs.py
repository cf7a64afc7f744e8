"""Deprecated: :mod:`planar_kinematics.pipeline.runtime.inputs`, where this module moved."""

from planar_kinematics.pipeline.moved import moved

moved(__name__, 'planar_kinematics.pipeline.runtime.inputs')

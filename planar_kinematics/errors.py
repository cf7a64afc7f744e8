"""
The one base of every error planar_kinematics raises on purpose.

Each layer names its own errors beneath it, in its ``errors`` module (as rosbags
gives each of its sub-packages its own): :mod:`planar_kinematics.core.errors`,
:mod:`planar_kinematics.locomotion.errors` and :mod:`planar_kinematics.pipeline.errors`.
A caller catches what it means (``except SingularShape``), or everything the
package refuses (``except PlanarKinematicsError``).  The errors of a bad value
are ``ValueError`` subclasses too, as they were, so ``except ValueError`` still
catches them.
"""


class PlanarKinematicsError(Exception):
    """An error planar_kinematics raises on purpose, with one line saying what is wrong."""

"""
The core's errors: a chain or body frame refused, a shape off a table or where beta is undefined.

Each is a ``ValueError`` subclass, as the core's refusals always were.
"""

from planar_kinematics.errors import PlanarKinematicsError


class CoreError(PlanarKinematicsError):
    """An error of the core layer."""


class ChainError(CoreError, ValueError):
    """A chain, a body frame or an input of theirs refused, naming the field and the value."""


class OutsideGrid(CoreError, ValueError):
    """A shape off a table's grid (a min_perturbation or connection table): no value there."""


class UndefinedFrame(CoreError, ValueError):
    """beta has no value at this shape (a principal_axes frame near its undefined sets)."""

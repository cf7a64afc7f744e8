"""
The locomotion layer's errors: a physics model refused, a shape it cannot answer.

Each is a ``ValueError`` subclass, as the layer's refusals always were.  A shape
off a connection table's grid is the core's
:class:`~planar_kinematics.core.errors.OutsideGrid`, named here too: a table of
either layer refuses a shape the same way.
"""

import math

from planar_kinematics.core.errors import OutsideGrid  # noqa: F401 (named here too)
from planar_kinematics.errors import PlanarKinematicsError


class LocomotionError(PlanarKinematicsError):
    """An error of the locomotion layer."""


class ModelError(LocomotionError, ValueError):
    """A physics model, its parameters, a connection table or a swim refused, in one line."""


class SingularShape(LocomotionError, ValueError):
    """The constraints do not fix xi at this shape (Omega_xi singular or ill-conditioned)."""

    def __init__(self, r, condition, limit):
        """
        Say which shape and how badly conditioned it is, in one line.

        :param r: the shape, or one configuration's propagated state (its ``r``)
        :param condition: the constraint matrix's condition number (inf: singular)
        :param limit: the largest condition number accepted
        """
        self.r, self.condition = list(getattr(r, 'r', r)), condition
        shape = ', '.join(f'{x:.6g}' for x in self.r)
        number = 'inf' if not math.isfinite(condition) else f'{condition:.3g}'
        super().__init__(f'shape r = [{shape}]: the constraints do not fix the body velocity '
                         f'(condition number {number} > {limit:g}); nothing published')

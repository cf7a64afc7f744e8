"""
The locomotion layer's errors: a physics model refused, a shape it cannot answer, a bad argument.

Each is a ``ValueError`` subclass, as the layer's refusals always were.  A shape
off a connection table's grid is the core's
:class:`~planar_kinematics.core.errors.OutsideGrid`, named here too: a table of
either layer refuses a shape the same way.

A library function names its own parameter (``joint_range``); only a command-line
layer knows how a user spells it (``--range``), and
:meth:`ArgumentError.spelled` lets it say so.
"""

import math

from planar_kinematics.core.errors import OutsideGrid  # noqa: F401 (named here too)
from planar_kinematics.errors import PlanarKinematicsError

NO_VALUE = object()   # ArgumentError: no value was given


class LocomotionError(PlanarKinematicsError):
    """An error of the locomotion layer."""


class ArgumentError(LocomotionError, ValueError):
    """
    A bad or missing value of a named argument.

    :param name: the function's parameter, e.g. ``'joint_range'``
    :param value: the value given, or ``NO_VALUE`` when one is missing
    :param problem: what is wrong; ``{name}`` in it stands for the argument's spelling
    """

    def __init__(self, name, value, problem):
        """Keep the parts; the message is :meth:`spelled` with the parameter's name."""
        self.name, self.value, self.problem = name, value, problem
        super().__init__(self.spelled())

    def spelled(self, spelling=None):
        """
        Return the message with the argument spelled as the caller's user knows it.

        :param spelling: e.g. ``'--range'``; default: ``'<name> ='``, as in
            ``joint_range = 4.0: must be in (0, pi] rad``
        """
        if spelling is None:
            head, spelling = f'{self.name} =', self.name
        else:
            head = spelling
        problem = self.problem.replace('{name}', spelling)
        if self.value is NO_VALUE:
            return problem
        value = self.value
        if isinstance(value, float):
            value = f'{value:g}'
        elif not isinstance(value, (int, list)):
            value = repr(value)
        return f'{head} {value}: {problem}'


class GaitError(LocomotionError, ValueError):
    """A gait, its parameters or a gait file refused, naming the field and the value."""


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

"""
The physics models of ``twist.source: connection``, one table: ``physics.model`` -> its module.

Every model gives the body velocity from the shape, xi_b = -A(r) r_dot, through a
Pfaffian Omega(r) [xi_b; r_dot] = 0 (:mod:`~planar_kinematics.locomotion.pfaffian`),
or, for a measured connection, from a table:

========================  ==================================================  ==============
``physics.model``         Omega(r)                                            energy output
========================  ==================================================  ==============
``viscous``               net drag wrench, resistive force theory             ``power``
                          (:mod:`~planar_kinematics.locomotion.viscous`)
``floating``              total momentum, in vacuum                           ``kinetic_energy``
                          (:mod:`~planar_kinematics.locomotion.inertial`)
``perfect_fluid``         total momentum with each link's added mass          ``kinetic_energy``
                          (:mod:`~planar_kinematics.locomotion.inertial`)
``wheeled``               the wheels' lateral velocities                      none
                          (:mod:`~planar_kinematics.locomotion.wheeled`)
``table``                 none: A(r) measured, read from a file               ``power`` if
                          (:mod:`~planar_kinematics.locomotion.table`)        the file has
                                                                              a metric
========================  ==================================================  ==============

:func:`physics_of` validates a model's parameters into its physics object, which
names its ``model`` and ``energy_output`` and builds the model's fast connection
(``physics.connection(chain)``: ``local_connection``, ``local_connection_one``,
``in_body_frame``, ``metric``).  The viscous names of earlier releases stay
importable from here.
"""

from typing import Protocol

from planar_kinematics.locomotion import inertial, table, viscous, wheeled
from planar_kinematics.locomotion.errors import ModelError, OutsideGrid  # noqa: F401
from planar_kinematics.locomotion.inertial import FLOATING, PERFECT_FLUID
from planar_kinematics.locomotion.pfaffian import (  # noqa: F401 (the public names)
    body_velocity_from_shape, CONDITION_LIMIT, connection_in_body_frame, pfaffian_connection,
    SingularShape)
from planar_kinematics.locomotion.table import TABLE
from planar_kinematics.locomotion.viscous import (  # noqa: F401 (the public names)
    Connection, Drag, drag_matrices, link_drag_matrix, local_connection, net_wrench_matrix, power,
    power_metric, VISCOUS)
from planar_kinematics.locomotion.wheeled import WHEELED

# physics.model -> the module whose ``physics(chain, model, **options)`` validates it.
MODEL_MODULES = {VISCOUS: viscous, FLOATING: inertial, PERFECT_FLUID: inertial,
                 WHEELED: wheeled, TABLE: table}
MODELS = tuple(MODEL_MODULES)
# The models that need each link's inertial (mass, centre of mass, izz): their modules say so.
INERTIAL_MODELS = tuple(name for name, module in MODEL_MODULES.items()
                        if getattr(module, 'NEEDS_INERTIALS', False))


class FastConnection(Protocol):
    """A model's fast connection on one chain, as the per-message pipeline calls it."""

    def local_connection_one(self, r):
        """Return A(r) ``(3, n)`` at one shape."""


class PhysicsModel(Protocol):
    """A validated ``physics.model``: what :func:`physics_of` returns."""

    model: str              # its physics.model name
    energy_output: object   # 'power', 'kinetic_energy' or None

    def connection(self, chain):
        """Return its :class:`FastConnection` on ``chain``."""


def physics_of(chain, model, **options):
    """
    Return the validated physics of ``model`` on ``chain``.

    :param model: one of :data:`MODELS`
    :param options: the ``physics.*`` (and ``chain.link_inertias``) values by their
        last name: drag_coefficient, drag_ratio, link_inertias, fluid_density,
        link_aspect_ratio, wheels, connection_table, table_length_scale,
        table_symmetry, table_interpolation; each model reads its own
    :raises ModelError: naming the offending parameter
    """
    if model not in MODEL_MODULES:
        raise ModelError(f'physics.model = {model!r}: must be one of {", ".join(MODELS)}')
    return MODEL_MODULES[model].physics(chain, model, **options)

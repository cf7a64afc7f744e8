"""
The inertial models: a chain with zero total momentum, in vacuum (floating) or an ideal fluid.

As GeometricSystemPlotter's ``Inertial_connection_discrete``:

- link i is a rigid body of mass m_i and rotational inertia I_i about its centre
  of mass, which sits at c_i = (c_x, c_y) in its medial frame g_i (zero from
  parameters; a URDF's ``<inertial>`` gives it): M_i = [[m, 0, -m c_y], [0, m, m c_x],
  [-m c_y, m c_x, I + m |c|^2]] in g_i (:func:`rigid_body_matrix`; default
  I_i = m_i L_i^2 / 12, a thin rod), diag(m, m, I) when c_i = 0;
- in an ideal fluid of planar density rho (``perfect_fluid``) the link is an
  ellipse with semi-axes a = L_i / 2 along it and b = ratio a across, and carries
  the added mass diag(rho pi b^2, rho pi a^2, rho pi (a^2 - b^2)^2 / 8) in g_i
  (:func:`added_mass_matrix`; Lamb, *Hydrodynamics* section 72; Newman, *Marine
  Hydrodynamics* table 4.2), about the ellipse's centre, the medial point, wherever
  the link's own centre of mass is.  sysplotter's ``Inertia_link`` writes the rotational
  term rho (a^2 - b^2)^2, without the pi / 8; this is the standard value;
- the locked inertia M(r) = sum_i J_i^T M_i J_i over [xi_b; r_dot]
  (:func:`locked_inertia`, J_i the notes' J_{g_i}); the kinetic energy is
  1/2 q_dot^T M q_dot;
- zero momentum: the momentum rows are M[0:3, :] [xi_b; r_dot] = 0, the shared
  Pfaffian step gives A = M_xixi^-1 M_xir (:func:`local_connection`);
- the shape metric is M_r = M_rr - M_rxi A (:func:`shape_metric`), and the kinetic
  energy of a motion at zero momentum is 1/2 r_dot^T M_r r_dot (:func:`kinetic_energy`).

``floating`` is the same with rho = 0.  Shapes: A ``(..., 3, n)``, M ``(..., 3 + n,
3 + n)``, M_r ``(..., n, n)``.  Units: kg, kg m^2, kg/m^2; energy in J.  The functions
are the readable formulation; :class:`Connection` computes A and M_r on the shared
tables (:class:`~planar_kinematics.locomotion.pfaffian.LinkTensorConnection`, T_i
the link's inertia plus added mass; diagonal when no centre of mass is off its
medial point, else with T_02 = -m c_y, T_12 = m c_x), and the tests hold the two equal.
"""

from dataclasses import dataclass
import math
import numbers

import numpy as np

from planar_kinematics.locomotion.errors import ModelError
from planar_kinematics.locomotion.pfaffian import (LinkTensorConnection, locked_matrix,
                                                   pfaffian_connection, require_mobile)
from planar_kinematics.locomotion.viscous import _per_link

FLOATING = 'floating'
PERFECT_FLUID = 'perfect_fluid'
# Both models' connection comes from the momentum of the links: they need every chain
# link's mass, centre of mass and izz, leaves included (from a URDF, its <inertial>s).
NEEDS_INERTIALS = True
DEFAULT_ASPECT_RATIO = 0.1


@dataclass(frozen=True)
class Inertia:
    """
    Validated inertial parameters, one value per link: m, I, the ellipse ratio b/a; rho.

    ``com_offsets`` ``(N, 2)``: each centre of mass in its medial frame g_i (zeros
    unless a URDF gives them); ``inertias`` are about those centres of mass.
    """

    model: str
    masses: np.ndarray
    inertias: np.ndarray
    fluid_density: float = 0.0
    aspect_ratio: np.ndarray = None
    com_offsets: np.ndarray = None
    energy_output = 'kinetic_energy'    # publish.kinetic_energy

    @classmethod
    def from_description(cls, chain, model=FLOATING, link_inertias=None, fluid_density=1.0,
                         link_aspect_ratio=DEFAULT_ASPECT_RATIO, com_offsets=None):
        """
        Validate the inertial parameters of a chain (masses: ``chain.link_masses``).

        :param model: ``'floating'`` (vacuum; the fluid options are ignored) or
            ``'perfect_fluid'``
        :param link_inertias: N values >= 0 (kg m^2) about each centre of mass; None or
            empty: thin rods, m L^2 / 12.  A link may be massless, or a point mass, so
            long as the locked inertia is not singular
        :param com_offsets: N pairs (c_x, c_y) (m), each centre of mass in its medial
            frame g_i (a URDF's, validated there); None: at the medial points
        :param fluid_density: rho > 0 (kg/m^2), perfect_fluid
        :param link_aspect_ratio: b/a in (0, 1], one number or one per link, perfect_fluid
        :raises ModelError: naming the offending parameter and value
        """
        masses = np.asarray(chain.link_masses, dtype=float)
        if link_inertias is None or (not isinstance(link_inertias, numbers.Real)
                                     and len(link_inertias) == 0):
            inertias = masses * chain.link_lengths ** 2 / 12.0
        else:
            if isinstance(link_inertias, numbers.Real):
                raise ModelError(f'chain.link_inertias = {link_inertias!r}: expected a list, '
                                 f'one value per link ({chain.N})')
            inertias = _per_link('chain.link_inertias', link_inertias, chain.N, zero=True)
        offsets = np.zeros((chain.N, 2)) if com_offsets is None else np.array(
            com_offsets, dtype=float).reshape(chain.N, 2)
        if model == FLOATING:
            return _invertible(chain, cls(model, masses, inertias, 0.0,
                                          np.full(chain.N, DEFAULT_ASPECT_RATIO), offsets))
        if isinstance(fluid_density, bool) or not isinstance(fluid_density, numbers.Real) \
                or not math.isfinite(fluid_density) or fluid_density <= 0.0:
            raise ModelError(f'physics.fluid_density = {fluid_density!r}: must be a positive, '
                             'finite number (kg/m^2; physics.model floating for a vacuum)')
        ratio = _per_link('physics.link_aspect_ratio', link_aspect_ratio, chain.N)
        for i, value in enumerate(ratio):
            if value > 1.0:
                where = ('physics.link_aspect_ratio' if isinstance(link_aspect_ratio,
                                                                   numbers.Real)
                         else f'physics.link_aspect_ratio[{i}]')
                raise ModelError(f'{where} = {value}: must be in (0, 1] (b / a: the ellipse '
                                 'of each link is longest along it)')
        return _invertible(chain, cls(model, masses, inertias, float(fluid_density), ratio,
                                      offsets))

    def cache_items(self):
        """Return what a min_perturbation table depends on besides the chain."""
        if not np.any(self.com_offsets):   # the same key as before offsets existed
            return (self.model, self.inertias, self.fluid_density, self.aspect_ratio)
        return (self.model, self.inertias, self.fluid_density, self.aspect_ratio,
                self.com_offsets)

    def connection(self, chain):
        """Return the fast :class:`Connection` of this model on ``chain``."""
        return Connection(chain, self)


def _invertible(chain, inertia):
    """
    Return ``inertia``, or refuse it when its locked inertia M_xixi is singular.

    M_xixi sums every link's M_i moved to the base: positive definite at every shape
    when one M_i is (a link with mass and izz > 0, or in a fluid), else judged at the
    straight shape.  Massless links and point masses are otherwise taken.
    """
    M = link_inertia_matrices(chain, inertia)                             # (N, 3, 3)
    if np.any(np.linalg.eigvalsh(M)[:, 0] > 0.0) or not chain.mobile:
        return inertia
    eigenvalues = np.linalg.eigvalsh(locked_inertia(chain, inertia, np.zeros(chain.n))[:3, :3])
    if eigenvalues[0] > 1e-12 * max(eigenvalues[-1], 0.0):
        return inertia
    light = [name for name, m, i in zip(chain.link_names, inertia.masses, inertia.inertias)
             if m <= 0.0 or i <= 0.0]
    raise ModelError(f'physics.model {inertia.model}: the locked inertia is singular (links '
                     f'{light} are massless or point masses, and no link has both mass and '
                     'izz): give them mass in chain.link_masses and izz in '
                     'chain.link_inertias (with a URDF: their <inertial>)')


def physics(chain, model, link_inertias=None, fluid_density=1.0,
            link_aspect_ratio=DEFAULT_ASPECT_RATIO, com_offsets=None, **_):
    """Return the validated :class:`Inertia` of ``model`` (other models' options ignored)."""
    return Inertia.from_description(chain, model, link_inertias, fluid_density,
                                    link_aspect_ratio, com_offsets)


# -- the model, one equation per function ------------------------------------

def rigid_body_matrix(mass, inertia, offset=(0.0, 0.0)):
    """
    Return M_i ``(..., 3, 3)``: a link's inertia in its medial frame g_i.

    With the centre of mass at c = (c_x, c_y) in g_i and a body velocity
    xi = (v_x, v_y, omega) of g_i, the centre of mass moves at
    (v_x - omega c_y, v_y + omega c_x), so the kinetic energy
    1/2 (m |v_c|^2 + I omega^2) is 1/2 xi^T M_i xi with
    M_i = [[m, 0, -m c_y], [0, m, m c_x], [-m c_y, m c_x, I + m |c|^2]]:
    diag(m, m, I) when the centre of mass is at the medial point.

    :param inertia: I about the centre of mass (kg m^2)
    :param offset: c ``(..., 2)`` (m)
    """
    offset = np.asarray(offset, dtype=float)
    mass, inertia, c_x, c_y = np.broadcast_arrays(
        np.asarray(mass, dtype=float), np.asarray(inertia, dtype=float),
        offset[..., 0], offset[..., 1])
    M = np.zeros(mass.shape + (3, 3))
    M[..., 0, 0] = M[..., 1, 1] = mass
    M[..., 0, 2] = M[..., 2, 0] = -mass * c_y
    M[..., 1, 2] = M[..., 2, 1] = mass * c_x
    M[..., 2, 2] = inertia + mass * (c_x * c_x + c_y * c_y)
    return M


def added_mass_matrix(density, a, b):
    """
    Return diag(rho pi b^2, rho pi a^2, rho pi (a^2 - b^2)^2 / 8): an ellipse's added mass.

    Semi-axes a along x, b along y, in an ideal fluid of planar density rho (Lamb
    section 72): moving along its major axis it carries the fluid of the circle on its
    minor axis, and across it the circle on its major axis.

    :return: ``(..., 3, 3)``
    """
    density, a, b = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (density, a, b)))
    M = np.zeros(a.shape + (3, 3))
    M[..., 0, 0] = density * math.pi * b ** 2
    M[..., 1, 1] = density * math.pi * a ** 2
    M[..., 2, 2] = density * math.pi * (a ** 2 - b ** 2) ** 2 / 8.0
    return M


def link_inertia_matrices(chain, inertia):
    """Return every link's inertia plus added mass in its medial frame ``(N, 3, 3)``."""
    offsets = (0.0, 0.0) if inertia.com_offsets is None else inertia.com_offsets
    M = rigid_body_matrix(inertia.masses, inertia.inertias, offsets)
    if inertia.fluid_density > 0.0:
        a = 0.5 * chain.link_lengths
        M = M + added_mass_matrix(inertia.fluid_density, a, inertia.aspect_ratio * a)
    return M


def locked_inertia(chain, inertia, r):
    """
    Return M(r) = sum_i J_i^T M_i J_i ``(..., 3 + n, 3 + n)`` over [xi_b; r_dot].

    :param r: joint values ``(..., n)``
    """
    require_mobile(chain)
    return locked_matrix(chain, link_inertia_matrices(chain, inertia), r)


def local_connection(chain, inertia, r):
    """
    Return A(r) = M_xixi^-1 M_xir: zero momentum, xi_b = -A r_dot (the base's medial frame).

    :return: ``(..., 3, n)``
    """
    return pfaffian_connection(locked_inertia(chain, inertia, r)[..., :3, :])


def shape_metric(chain, inertia, r):
    """
    Return M_r(r) = M_rr - M_rxi A ``(..., n, n)``: the kinetic energy is 1/2 r_dot^T M_r r_dot.

    :param r: joint values ``(..., n)``
    """
    M = locked_inertia(chain, inertia, r)
    A = pfaffian_connection(M[..., :3, :])
    return M[..., 3:, 3:] - M[..., 3:, :3] @ A


def kinetic_energy(M_r, r_dot):
    """Return 1/2 r_dot^T M_r r_dot (J): shape metrics ``(..., n, n)``, rates ``(..., n)``."""
    r_dot = np.asarray(r_dot, dtype=float)
    return 0.5 * np.einsum('...i,...ij,...j->...', r_dot, M_r, r_dot)


def kinetic_energy_of_links(chain, inertia, xi_links):
    """
    Return sum_i 1/2 xi_i^T M_i xi_i from the links' medial body velocities ``(..., N, 3)``.

    Equal to 1/2 r_dot^T M_r r_dot when the xi_i follow from xi_b = -A r_dot.
    """
    xi = np.asarray(xi_links, dtype=float)
    M = link_inertia_matrices(chain, inertia)                             # (N, 3, 3)
    return 0.5 * np.einsum('...ni,nij,...nj->...', xi, M, xi)


# -- the fast path -----------------------------------------------------------

class Connection(LinkTensorConnection):
    """
    A and M_r of an inertial model on the shared tables (T_i = M_i plus added mass).

    The tables' diagonal path when every centre of mass is at its medial point; else
    the general one, T_02 = -m c_y and T_12 = m c_x.
    """

    def __init__(self, chain, inertia):
        """
        Build it for a mobile chain.

        :param inertia: :class:`Inertia`
        :raises ModelError: for a fixed chain, or inertias that overflow at every shape
        """
        require_mobile(chain)
        self.inertia = inertia
        with np.errstate(all='ignore'):
            M = link_inertia_matrices(chain, inertia)                     # (N, 3, 3)
        T = np.einsum('...ii->...i', M)                                   # (N, 3)
        super().__init__(chain, *T.T, d=M[:, 0, 2], e=M[:, 1, 2])
        self.refuse_unless_finite(M, f'chain.link_masses {inertia.masses.tolist()}, '
                                     f'chain.link_inertias {inertia.inertias.tolist()}',
                                  'inertias')

    def kinetic_energy(self, r, r_dot):
        """Return 1/2 r_dot^T M_r(r) r_dot (J) for joint values and rates ``(..., n)``."""
        _, M_r = self.metric(r)
        return kinetic_energy(M_r, r_dot)

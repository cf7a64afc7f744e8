"""
The viscous model: a drag-dominated (low Reynolds number) swimmer, xi = -A(r) r_dot.

The model is resistive force theory as in GeometricSystemPlotter's low-Re
N-link systems:

- link i of length L_i moving with body velocity xi_i = (v_x, v_y, omega) at
  its medial frame g_i feels the drag wrench -D_i xi_i,
  D_i = c diag(L_i, k L_i, k L_i^3 / 12) (:func:`link_drag_matrix`): c the
  longitudinal drag per unit length, k the drag ratio (lateral/longitudinal).
  This is the force density -c [(V.t) t + k (V.n) n] integrated exactly along
  a straight link; no end effects, no interaction between links;
- each link's wrench is moved to the base frame g_b by the dual of the
  velocity map, (Ad^-1_{g_i})^T, so that the net wrench on the body is
  Omega(r) [xi_b; r_dot] with Omega = sum_i (Ad^-1_{g_i})^T (-D_i) J_i
  (:func:`net_wrench_matrix`), J_i the Jacobian of g_i (the notes' J_{g_i});
- with no inertia the net wrench is zero: xi_b = -A(r) r_dot with
  A = Omega_xi^-1 Omega_r (:func:`local_connection`, the shared Pfaffian step
  :func:`~planar_kinematics.locomotion.pfaffian.pfaffian_connection`), Omega_xi the
  first three columns.  A does not depend on c;
- the dissipated power is P = r_dot^T M(r) r_dot,
  M = sum_i (J_i [-A; I])^T D_i (J_i [-A; I]) (:func:`power_metric`);
- in a body frame beta(r), A_beta as for every model
  (:func:`~planar_kinematics.locomotion.pfaffian.connection_in_body_frame`).

Shapes: A is ``(..., 3, n)`` (rows v_x, v_y, omega; a column per joint),
Omega ``(..., 3, 3 + n)``, M ``(..., n, n)``; every function takes joint values
``(..., n)`` with any batch axes.  The functions above are the readable
formulation; :class:`Connection` computes A (and M) faster on the shared tables of
:class:`~planar_kinematics.locomotion.pfaffian.LinkTensorConnection` (T_i = D_i), and
the tests hold the two equal.  Units: with c in N s / m^2 and
lengths in m, D is in N s / m (force rows) and N m s (moment row), and P in W.
"""

from dataclasses import dataclass
import math
import numbers

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.locomotion.errors import ModelError
from planar_kinematics.locomotion.pfaffian import (LinkTensorConnection, pfaffian_connection,
                                                   require_mobile)

VISCOUS = 'viscous'


@dataclass(frozen=True)
class Drag:
    """Validated drag parameters, one value per link: c (drag_coefficient) and k (drag_ratio)."""

    coefficient: np.ndarray
    ratio: np.ndarray
    model = VISCOUS
    energy_output = 'power'    # publish.power: the dissipated power

    def cache_items(self):
        """Return what a min_perturbation table depends on besides the chain: k (A ignores c)."""
        return (self.ratio,)

    def connection(self, chain):
        """Return the fast :class:`Connection` of this model on ``chain``."""
        return Connection(chain, self)

    @classmethod
    def from_description(cls, chain, drag_coefficient=1.0, drag_ratio=2.0,
                         field='physics'):
        """
        Validate drag parameters for a chain; a number applies to every link, a list per link.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
        :param drag_coefficient: c > 0, longitudinal drag per unit length (N s / m^2)
        :param drag_ratio: k > 0, lateral over longitudinal drag (2: slender body in a
            viscous fluid; large: a snake whose links cannot slip sideways)
        :param field: the parameter prefix named in error messages
        :raises ModelError: naming the offending field and value
        """
        return cls(_per_link(f'{field}.drag_coefficient', drag_coefficient, chain.N),
                   _per_link(f'{field}.drag_ratio', drag_ratio, chain.N))


def physics(chain, model=VISCOUS, drag_coefficient=1.0, drag_ratio=2.0, **_):
    """Return the validated :class:`Drag` (other models' options ignored)."""
    return Drag.from_description(chain, drag_coefficient, drag_ratio)


def _per_link(field, value, N, zero=False):
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        values = [float(value)] * N
    elif isinstance(value, (list, tuple, np.ndarray)) and all(
            isinstance(v, numbers.Real) and not isinstance(v, bool) for v in value):
        values = [float(v) for v in value]
        if len(values) != N:
            raise ModelError(f'{field} has {len(values)} values: expected one number or one '
                             f'per link ({N})')
    else:
        raise ModelError(f'{field} = {value!r}: expected a number or a list of numbers, one '
                         'per link')
    for i, v in enumerate(values):
        if not math.isfinite(v) or v < 0.0 or (v == 0.0 and not zero):
            where = field if len(set(values)) == 1 else f'{field}[{i}]'
            raise ModelError(f'{where} = {v}: must be positive and finite'
                             + (' (or 0)' if zero else ''))
    return np.array(values)


# -- the model, one equation per function ------------------------------------

def link_drag_matrix(length, c, k):
    """
    Return D_i = c diag(L_i, k L_i, k L_i^3 / 12): the drag of one link at its midpoint.

    Resistive force theory integrated along a straight link of length L:
    int -c (v_x) ds = -c L v_x, int -c k (v_y + omega s) ds = -c k L v_y and
    the moment int s (-c k (v_y + omega s)) ds = -c k L^3 / 12 omega.

    :return: ``(..., 3, 3)``
    """
    length, c, k = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (length, c, k)))
    D = np.zeros(length.shape + (3, 3))
    D[..., 0, 0] = c * length
    D[..., 1, 1] = c * k * length
    D[..., 2, 2] = c * k * length ** 3 / 12.0
    return D


def drag_matrices(chain, drag):
    """Return every link's D_i ``(N, 3, 3)``."""
    return link_drag_matrix(chain.link_lengths, drag.coefficient, drag.ratio)


def net_wrench_matrix(chain, drag, r):
    """
    Return Omega(r) = sum_i (Ad^-1_{g_i})^T (-D_i) J_i: [xi_b; r_dot] -> net wrench in g_b.

    The wrench is (F_x, F_y, tau) in the base link's medial frame g_b; by duality
    with the velocity map, wrench . xi_b = sum_i (-D_i xi_i) . xi_i for rigid motions.

    :param r: joint values ``(..., n)``
    :return: ``(..., 3, 3 + n)``
    """
    require_mobile(chain)
    r = np.asarray(r, dtype=float)
    J = chain.jacobians(r).g                                  # (..., N, 3, 3 + n)
    Ad_inv_g = se2.Ad_inv(chain.compose_frames(r).g)          # (..., N, 3, 3)
    D = drag_matrices(chain, drag)
    return np.sum(np.swapaxes(Ad_inv_g, -1, -2) @ (-D) @ J, axis=-3)


def local_connection(chain, drag, r):
    """
    Return A(r) = Omega_xi^-1 Omega_r, with xi_b = -A r_dot (the base link's medial frame).

    :param r: joint values ``(..., n)``
    :return: ``(..., 3, n)``
    """
    return pfaffian_connection(net_wrench_matrix(chain, drag, r))


def power_metric(chain, drag, r, A=None):
    """
    Return M(r) = sum_i (J_i [-A; I])^T D_i (J_i [-A; I]): the dissipated power r_dot^T M r_dot.

    :param r: joint values ``(..., n)``
    :param A: the local connection at r, if already known
    :return: ``(..., n, n)``
    """
    r = np.asarray(r, dtype=float)
    A = local_connection(chain, drag, r) if A is None else A
    J = chain.jacobians(r).g                                  # (..., N, 3, 3 + n)
    eye = np.broadcast_to(np.eye(chain.n), A.shape[:-2] + (chain.n, chain.n))
    J_shape = J @ np.concatenate([-A, eye], axis=-2)[..., None, :, :]   # (..., N, 3, n)
    D = drag_matrices(chain, drag)
    return np.sum(np.swapaxes(J_shape, -1, -2) @ D @ J_shape, axis=-3)


def power(chain, drag, xi_links):
    """
    Return P = sum_i xi_i^T D_i xi_i from the links' medial body velocities ``(..., N, 3)``.

    Equal to r_dot^T M r_dot when the xi_i follow from xi_b = -A r_dot.
    """
    xi = np.asarray(xi_links, dtype=float)
    d = np.einsum('...ii->...i', drag_matrices(chain, drag))  # (N, 3)
    return np.sum(d * xi * xi, axis=(-1, -2))


# -- the fast path -----------------------------------------------------------

class Connection(LinkTensorConnection):
    """The viscous connection and power metric on the shared tables (T_i = D_i)."""

    def __init__(self, chain, drag):
        """
        Build it for a mobile chain.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
        :param drag: :class:`Drag`
        :raises ModelError: for a fixed chain, or drag that overflows at every shape
        """
        require_mobile(chain)
        self.drag = drag
        with np.errstate(all='ignore'):   # overflow: refused below, in one line
            D = np.einsum('...ii->...i', drag_matrices(chain, drag))    # (N, 3)
        # In units of the largest c, as the drag ratio k decides the motion.
        super().__init__(chain, *D.T, scale=float(drag.coefficient.max()))
        self.refuse_unless_finite(D, f'physics.drag_ratio {drag.ratio.tolist()}, '
                                     f'physics.drag_coefficient {drag.coefficient.tolist()}',
                                  'drag matrices')

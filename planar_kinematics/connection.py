"""
The local connection of a drag-dominated (low Reynolds number) swimmer: xi = -A(r) r_dot.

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
  A = Omega_xi^-1 Omega_r (:func:`local_connection`), Omega_xi the first three
  columns.  A does not depend on c;
- the dissipated power is P = r_dot^T M(r) r_dot,
  M = sum_i (J_i [-A; I])^T D_i (J_i [-A; I]) (:func:`power_metric`);
- in a body frame beta(r) the notes' generalized body frame equation gives
  A_beta = Ad^-1_beta (A - T_beta R_{beta^-1} d beta / d r), with
  xi_beta = -A_beta r_dot (:func:`connection_in_body_frame`).

Shapes: A is ``(..., 3, n)`` (rows v_x, v_y, omega; a column per joint),
Omega ``(..., 3, 3 + n)``, M ``(..., n, n)``; every function takes joint values
``(..., n)`` with any batch axes.  The functions above are the readable
formulation; :class:`Connection` computes A (and M) faster on precomputed
tables, and the tests hold the two equal.  Units: with c in N s / m^2 and
lengths in m, D is in N s / m (force rows) and N m s (moment row), and P in W.
"""

from dataclasses import dataclass
import math
import numbers

import numpy as np

from planar_kinematics import se2

VISCOUS = 'viscous'
MODELS = (VISCOUS,)


@dataclass(frozen=True)
class Drag:
    """Validated drag parameters, one value per link: c (drag_coefficient) and k (drag_ratio)."""

    coefficient: np.ndarray
    ratio: np.ndarray

    @classmethod
    def from_description(cls, chain, drag_coefficient=1.0, drag_ratio=2.0,
                         field='physics'):
        """
        Validate drag parameters for a chain; a number applies to every link, a list per link.

        :param chain: the :class:`~planar_kinematics.chain.Chain`
        :param drag_coefficient: c > 0, longitudinal drag per unit length (N s / m^2)
        :param drag_ratio: k > 0, lateral over longitudinal drag (2: slender body in a
            viscous fluid; large: a snake whose links cannot slip sideways)
        :param field: the parameter prefix named in error messages
        :raises ValueError: naming the offending field and value
        """
        return cls(_per_link(f'{field}.drag_coefficient', drag_coefficient, chain.N),
                   _per_link(f'{field}.drag_ratio', drag_ratio, chain.N))


def _per_link(field, value, N):
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        values = [float(value)] * N
    elif isinstance(value, (list, tuple, np.ndarray)) and all(
            isinstance(v, numbers.Real) and not isinstance(v, bool) for v in value):
        values = [float(v) for v in value]
        if len(values) != N:
            raise ValueError(f'{field} has {len(values)} values: expected one number or one '
                             f'per link ({N})')
    else:
        raise ValueError(f'{field} = {value!r}: expected a number or a list of numbers, one '
                         'per link')
    for i, v in enumerate(values):
        if not math.isfinite(v) or v <= 0.0:
            where = field if len(set(values)) == 1 else f'{field}[{i}]'
            raise ValueError(f'{where} = {v}: must be positive and finite')
    return np.array(values)


def _require_mobile(chain):
    if not chain.mobile:
        raise ValueError('the local connection needs chain.base mobile: a fixed chain does not '
                         'swim (its base velocity is zero)')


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
    _require_mobile(chain)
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
    Omega = net_wrench_matrix(chain, drag, r)
    return np.linalg.solve(Omega[..., :3], Omega[..., 3:])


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


def connection_in_body_frame(body_frame, r, A):
    """
    Return A_beta = Ad^-1_beta (A - T_beta R_{beta^-1} d beta / d r): xi_beta = -A_beta r_dot.

    The notes' generalized body frame equation (2.63) with xi_b = -A r_dot:
    xi_beta = Ad^-1_beta (xi_b + v_beta), v_beta = T_beta R_{beta^-1} (d beta / d r) r_dot.

    :param body_frame: the :class:`~planar_kinematics.body_frame.BodyFrame`
    :param r: joint values ``(..., n)``
    :param A: the local connection in g_b at r ``(..., 3, n)``
    :return: ``(..., 3, n)``
    """
    beta, S = body_frame.spatial_jacobian(r)
    return se2.Ad_inv(beta) @ (A - S)


def power(chain, drag, xi_links):
    """
    Return P = sum_i xi_i^T D_i xi_i from the links' medial body velocities ``(..., N, 3)``.

    Equal to r_dot^T M r_dot when the xi_i follow from xi_b = -A r_dot.
    """
    xi = np.asarray(xi_links, dtype=float)
    d = np.einsum('...ii->...i', drag_matrices(chain, drag))  # (N, 3)
    return np.sum(d * xi * xi, axis=(-1, -2))


# -- the fast path -----------------------------------------------------------

class Connection:
    """
    The connection (in g_b or beta) and power metric of a chain, on the core's tables.

    The same equations as the functions above, rearranged: J_i = Ad^-1_{g_i} [I, S_i]
    with S_i the shape-induced spatial-velocity Jacobian of link i in g_b
    (sign_ij times joint j's screw s_j), so with the link's drag in g_b,
    K_i = (Ad^-1_{g_i})^T D_i Ad^-1_{g_i}, Omega = -[sum_i K_i, sum_j C_j s_j] where
    C_j = sum_i sign_ij K_i, and M = sum_i (S_i - A)^T K_i (S_i - A).  K_i has a
    closed form from the rows of Ad^-1_{g_i}: (u_x, u_y, -p_y), (-u_y, u_x, p_x),
    (0, 0, 1), with u the heading of g_i and p = conj(u) g_i.
    """

    def __init__(self, chain, drag):
        """
        Build it for a mobile chain.

        :param chain: the :class:`~planar_kinematics.chain.Chain`
        :param drag: :class:`Drag`
        :raises ValueError: for a fixed chain
        """
        _require_mobile(chain)
        self.chain, self.drag = chain, drag
        lengths = chain.link_lengths
        self._a = drag.coefficient * lengths                             # (N,)
        self._b = self._a * drag.ratio
        self._c = self._b * lengths ** 2 / 12.0
        self._sign = chain.kernels.spatial_sign                          # (N, n)

    def _tables(self, r):
        """Return K (..., N, 3, 3) and the joint screws s (..., 3, n) at joint values r."""
        kernels, chain = self.chain.kernels, self.chain
        theta, u, f, g, h = kernels.planar(r)
        p = np.conj(u) * g
        zero, one = np.zeros(u.shape), np.ones(u.shape)
        row0 = np.stack([u.real, u.imag, -p.imag], axis=-1)           # (..., N, 3)
        row1 = np.stack([-u.imag, u.real, p.real], axis=-1)
        row2 = np.stack([zero, zero, one], axis=-1)
        K = (self._a[:, None, None] * row0[..., :, None] * row0[..., None, :]
             + self._b[:, None, None] * row1[..., :, None] * row1[..., None, :]
             + self._c[:, None, None] * row2[..., :, None] * row2[..., None, :])
        S_v, S_w = kernels.screws(u, f)
        links = chain.joint_link
        s = np.stack(np.broadcast_arrays(S_v[..., links].real, S_v[..., links].imag,
                                         S_w[links]), axis=-2)           # (..., 3, n)
        return K, s

    def local_connection(self, r):
        """
        Return the local connection A(r) in g_b (xi_b = -A r_dot).

        :param r: joint values ``(..., n)``
        :return: ``(..., 3, n)``
        """
        return self._A(*self._tables(np.asarray(r, dtype=float)))

    def _A(self, K, s):
        chain = self.chain
        K_sum = K.sum(axis=-3)                                           # (..., 3, 3)
        # C_j = sum_i sign_ij K_i as one product over links.
        C = (np.swapaxes(K.reshape(K.shape[:-2] + (9,)), -1, -2) @ self._sign)
        C = C.reshape(K.shape[:-3] + (3, 3, chain.n))                   # (..., 3, 3, n)
        K_S = np.einsum('...abj,...bj->...aj', C, s)
        return np.linalg.solve(K_sum, K_S)

    def in_body_frame(self, body_frame, r):
        """Return A_beta (..., 3, n) in a body frame (xi_beta = -A_beta r_dot)."""
        return connection_in_body_frame(body_frame, r, self.local_connection(r))

    def metric(self, r):
        """
        Return (A, M): the connection in g_b ``(..., 3, n)`` and the power metric ``(..., n, n)``.

        :param r: joint values ``(..., n)``
        """
        K, s = self._tables(np.asarray(r, dtype=float))
        A = self._A(K, s)
        Y = s[..., None, :, :] * self._sign[:, None, :] - A[..., None, :, :]  # S_i - A
        M = np.sum(np.swapaxes(Y, -1, -2) @ K @ Y, axis=-3)
        return A, M

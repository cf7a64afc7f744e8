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
- with no inertia the net wrench is zero: xi_b = -A(r) r_dot
  (:func:`body_velocity_from_shape`) with A = Omega_xi^-1 Omega_r
  (:func:`local_connection`), Omega_xi the first three columns.  A does not
  depend on c;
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
from operator import mul

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.kernels import heading_of_half
from planar_kinematics.core.state import KinematicState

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

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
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


def body_velocity_from_shape(A, r_dot):
    """
    Return xi = -A(r) r_dot: the body velocity the local connection gives for shape rates.

    The same equation in g_b (A, xi_b) and in a body frame (A_beta, xi_beta).

    :param A: the local connection ``(..., 3, n)``, or one configuration's as 3 rows
        of n floats (then the result is 3 floats)
    :param r_dot: joint rates ``(..., n)``, or n floats
    :return: ``(..., 3)``, or a list of 3 floats
    """
    if isinstance(A, list):
        return [-sum(map(mul, row, r_dot)) for row in A]
    return -(np.asarray(A) @ np.asarray(r_dot, dtype=float)[..., None])[..., 0]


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

    :param body_frame: the :class:`~planar_kinematics.core.body_frame.BodyFrame`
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

def _joints(r):
    """Return joint values as an array, or a KinematicState as it is."""
    return r if isinstance(r, KinematicState) else np.asarray(r, dtype=float)


class Connection:
    """
    The connection (in g_b or beta) and power metric of a chain, on the core's tables.

    The same equations as the functions above, rearranged: J_i = Ad^-1_{g_i} [I, S_i]
    with S_i the shape-induced spatial-velocity Jacobian of link i in g_b
    (sign_ij times joint j's screw s_j), so with the link's drag in g_b,
    K_i = (Ad^-1_{g_i})^T D_i Ad^-1_{g_i}, Omega = -[sum_i K_i, sum_j C_j s_j] where
    C_j = sum_i sign_ij K_i, and M = sum_i (S_i - A)^T K_i (S_i - A).  K_i has a
    closed form from the rows of Ad^-1_{g_i}: (u_x, u_y, -p_y), (-u_y, u_x, p_x),
    (0, 0, 1), with u the heading of g_i and p = conj(u) g_i, so its six entries
    are elementwise products on (..., N) arrays and the 3 x 3 solve is by the
    adjugate.
    """

    def __init__(self, chain, drag):
        """
        Build it for a mobile chain.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
        :param drag: :class:`Drag`
        :raises ValueError: for a fixed chain
        """
        _require_mobile(chain)
        self.chain, self.drag = chain, drag
        lengths = chain.link_lengths
        # K is kept in units of the largest c (A does not depend on c; M is scaled back),
        # so that the adjugate's cubes cannot overflow for any valid c.
        self._scale = float(drag.coefficient.max())
        with np.errstate(all='ignore'):   # overflow: refused below, in one line
            self._a = drag.coefficient / self._scale * lengths            # (N,)
            self._b = self._a * drag.ratio
            self._c = self._b * lengths ** 2 / 12.0
        self._sign = chain.kernels.spatial_sign                          # (N, n)
        # Plain-Python copies for one configuration (local_connection_one).
        self._abc = list(zip(self._a.tolist(), self._b.tolist(), self._c.tolist()))
        self._joint_links = chain.joint_link.tolist()
        self._revolute = chain.kernels.revolute_list
        self._zeros = [0.0] * chain.n
        # Finite but extreme drag or lengths (k = 1e308, L = 1e-300) make Omega_xi
        # overflow or vanish for every shape: refuse them here, not once per message.
        with np.errstate(all='ignore'):
            try:
                A, M = self.metric(np.zeros(chain.n))
                finite = np.all(np.isfinite(A)) and np.all(np.isfinite(M)) and all(
                    math.isfinite(a) for row in self.local_connection_one(self._zeros)
                    for a in row)
            except ArithmeticError:
                finite = False
        if not finite:
            raise ValueError(
                f'physics.drag_ratio {drag.ratio.tolist()}, physics.drag_coefficient '
                f'{drag.coefficient.tolist()} and chain.link_lengths '
                f'{chain.link_lengths.tolist()}: the local connection is not finite even at '
                'the straight shape (the drag matrices overflow or vanish)')

    def _tables(self, r):
        """
        Return K's six entries (6, ..., N) and the joint screws s (3, ..., n) at joints r.

        The entries are K_00, K_01, K_02, K_11, K_12, K_22 of the symmetric K_i; the
        screws (v_x, v_y, omega) of joint j in g_b (revolute: -i f_j, prismatic: u_j).
        """
        chain = self.chain
        kernels = chain.kernels
        if isinstance(r, KinematicState):
            # One configuration's poses, as propagated for its update.
            _, u, f, g, _ = r.arrays()
            L = chain.joint_link
            ig = 1j * g
            screws = np.where(chain.revolute == 1.0, -1j * f[L], u[L])
        else:
            u = heading_of_half(np.tan(kernels.half_angles(r)))
            ig, screws = kernels.i_medial(u, r)                   # i g (..., N), (..., n)
        c, s = u.real, u.imag
        p = np.conj(u) * ig                                       # i conj(u) g = i p
        p_x, p_y = p.imag, -p.real
        a, b = self._a, self._b
        ac, bs, as_, bc = a * c, b * s, a * s, b * c
        K = np.stack([ac * c + bs * s, (ac - bc) * s, -ac * p_y - bs * p_x,
                      as_ * s + bc * c, -as_ * p_y + bc * p_x,
                      a * p_y * p_y + b * p_x * p_x + self._c])    # (6, ..., N)
        omega = np.broadcast_to(self.chain.revolute, screws.shape)
        return K, np.stack([screws.real, screws.imag, omega])

    def local_connection(self, r):
        """
        Return the local connection A(r) in g_b (xi_b = -A r_dot).

        :param r: joint values ``(..., n)``, or a :class:`KinematicState`
        :return: ``(..., 3, n)``
        """
        return self._A(*self._tables(_joints(r)))

    def _A(self, K, s):
        # C_j = sum_i sign_ij K_i: the six entries times the sign table, one product.
        C00, C01, C02, C11, C12, C22 = K @ self._sign                    # (..., n) each
        s0, s1, s2 = s
        KS = (C00 * s0 + C01 * s1 + C02 * s2, C01 * s0 + C11 * s1 + C12 * s2,
              C02 * s0 + C12 * s1 + C22 * s2)
        # (sum_i K_i)^-1 by its adjugate (symmetric 3 x 3).
        k00, k01, k02, k11, k12, k22 = K.sum(axis=-1)[..., None]
        m00, m01, m02 = k11 * k22 - k12 * k12, k02 * k12 - k01 * k22, k01 * k12 - k02 * k11
        m11, m12, m22 = k00 * k22 - k02 * k02, k01 * k02 - k00 * k12, k00 * k11 - k01 * k01
        determinant = k00 * m00 + k01 * m01 + k02 * m02
        x, y, w = KS
        return np.stack([m00 * x + m01 * y + m02 * w, m01 * x + m11 * y + m12 * w,
                         m02 * x + m12 * y + m22 * w], axis=-2) / determinant[..., None, :]

    def local_connection_one(self, r):
        """
        Return A(r) of one configuration as 3 rows of n floats: the node's per-message path.

        The same equations as :meth:`local_connection` in plain Python on
        :meth:`~planar_kinematics.core.kernels.Kernels.propagate`'s medial frames: the
        sums C_j = sum_i sign_ij K_i are suffix sums (joints distal of the base) and
        minus prefix sums (proximal), a few microseconds where numpy's per-call
        overhead on one configuration costs tens.

        :param r: n joint values, or the :class:`KinematicState` of one configuration
            (its poses are used: nothing is propagated again)
        """
        chain = self.chain
        if isinstance(r, KinematicState):
            e, z = r.e, r.z
        else:
            e, z = chain.kernels.propagate(r, self._zeros)[:2]
        # prefix[i]: the six entries of K summed over the links before i, for i = 0..N.
        x0 = x1 = x2 = x3 = x4 = x5 = 0.0
        prefix = [(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)]
        for (a, b, c), u, g in zip(self._abc, e, z):
            cos, sin = u.real, u.imag
            p = u.conjugate() * g
            p_x, p_y = p.real, p.imag
            a_cos, b_sin, a_sin, b_cos = a * cos, b * sin, a * sin, b * cos
            x0 += a_cos * cos + b_sin * sin
            x1 += (a_cos - b_cos) * sin
            x2 -= a_cos * p_y + b_sin * p_x
            x3 += a_sin * sin + b_cos * cos
            x4 += b_cos * p_x - a_sin * p_y
            x5 += a * p_y * p_y + b * p_x * p_x + c
            prefix.append((x0, x1, x2, x3, x4, x5))
        total = prefix[-1]
        half, b_link = chain.kernels.half_list, chain.base_link
        columns = []
        for L, revolute in zip(self._joint_links, self._revolute):
            if L > b_link:
                C = [t - q for t, q in zip(total, prefix[L])]
            else:
                C = [-q for q in prefix[L]]
            if revolute:
                f = z[L] - e[L] * half[L]
                s0, s1, s2 = f.imag, -f.real, 1.0
            else:
                s0, s1, s2 = e[L].real, e[L].imag, 0.0
            c00, c01, c02, c11, c12, c22 = C
            columns.append((c00 * s0 + c01 * s1 + c02 * s2, c01 * s0 + c11 * s1 + c12 * s2,
                            c02 * s0 + c12 * s1 + c22 * s2))
        k00, k01, k02, k11, k12, k22 = total
        m00, m01, m02 = k11 * k22 - k12 * k12, k02 * k12 - k01 * k22, k01 * k12 - k02 * k11
        m11, m12, m22 = k00 * k22 - k02 * k02, k01 * k02 - k00 * k12, k00 * k11 - k01 * k01
        inverse = 1.0 / (k00 * m00 + k01 * m01 + k02 * m02)
        rows = ((m00, m01, m02), (m01, m11, m12), (m02, m12, m22))
        return [[(m0 * x + m1 * y + m2 * w) * inverse for x, y, w in columns]
                for m0, m1, m2 in rows]

    def in_body_frame(self, body_frame, r):
        """Return A_beta (..., 3, n) in a body frame (xi_beta = -A_beta r_dot)."""
        return connection_in_body_frame(body_frame, r, self.local_connection(r))

    def metric(self, r):
        """
        Return (A, M): the connection in g_b ``(..., 3, n)`` and the power metric ``(..., n, n)``.

        :param r: joint values ``(..., n)``, or the :class:`KinematicState` of one
            configuration (its poses are used: nothing is propagated again)
        """
        K, s = self._tables(_joints(r))
        A = self._A(K, s)
        k00, k01, k02, k11, k12, k22 = K
        K = np.stack([np.stack([k00, k01, k02], -1), np.stack([k01, k11, k12], -1),
                      np.stack([k02, k12, k22], -1)], -2)                # (..., N, 3, 3)
        S = np.moveaxis(s, 0, -2)                                        # (..., 3, n)
        Y = S[..., None, :, :] * self._sign[:, None, :] - A[..., None, :, :]  # S_i - A
        M = np.sum(np.swapaxes(Y, -1, -2) @ K @ Y, axis=-3)
        return A, self._scale * M

"""
The step every physics model shares: a Pfaffian constraint Omega(r) [xi_b; r_dot] = 0 -> A(r).

Each model (:mod:`~planar_kinematics.locomotion.viscous`,
:mod:`~planar_kinematics.locomotion.inertial`,
:mod:`~planar_kinematics.locomotion.wheeled`) gives three rows Omega(r) = [Omega_xi, Omega_r]
``(..., 3, 3 + n)`` in the base link's medial frame g_b; then
xi_b = -A(r) r_dot with A = Omega_xi^-1 Omega_r (:func:`pfaffian_connection`), and in a
body frame beta(r), A_beta = Ad^-1_beta (A - T_beta R_{beta^-1} d beta / d r)
(:func:`connection_in_body_frame`, the notes' eq. 2.63).

Conventions: A is ``(..., 3, n)`` (rows v_x, v_y, omega; a column per joint).

The fast path :class:`LinkTensorConnection` serves every model whose Omega is
sum_i (Ad^-1_{g_i})^T T_i J_i with T_i symmetric in the medial frame g_i and
T_01 = 0: the viscous drag D_i (diagonal), a link's inertia (with added mass;
T_02, T_12 from a centre of mass off the medial point).  Its locked matrix is
symmetric positive definite, so it needs no conditioning check; the wheeled
model's square constraint matrix does (:data:`CONDITION_LIMIT`).

The derivative dA/dr every Pfaffian model shares (:func:`pfaffian_derivative`, what the
constraint curvature and the gait optimiser need): each model writes its Omega as
sum_i L_i(r) [I, S_i], S_i the link's spatial Jacobian in g_b
(:meth:`~planar_kinematics.core.chain.Chain.spatial_jacobians`), L_i = -(Ad^-1_{g_i})^T
T_i Ad^-1_{g_i} for link tensors, W_i Ad^-1_{g_i} (W_i constant) for wheels.  With
sigma_ij = S_i[:, j], the spatial velocity of link i per unit r_dot_j:

- d Ad^-1_{g_i} / dr_j = -Ad^-1_{g_i} ad(sigma_ij)   (d Ad_g = ad(sigma) Ad_g), so each
  model's dL_i / dr_j follows (:func:`link_tensor_rows`);
- dS_i[:, k] / dr_j = ad(sigma_ij) S_i[:, k] when joint j lies nearer the base than
  joint k, else 0 (the product-of-exponentials rule);
- dA / dr_j = Omega_xi^-1 (d Omega_r / dr_j - d Omega_xi / dr_j A);
- the metric M = sum_i (S_i - A)^T K_i (S_i - A), K_i = -L_i (power for the viscous model,
  kinetic energy for an inertial one) follows by the product rule from the same three.
"""

from collections import namedtuple

import math
from operator import mul

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.kernels import heading_of_half
from planar_kinematics.core.state import KinematicState
from planar_kinematics.locomotion.errors import ModelError, SingularShape  # noqa: F401

# A shape whose constraint matrix Omega_xi has a 1-norm condition number above this (its
# moment column measured in units of the chain's length, so the number does not depend
# on the unit of length) is singular: the solve would lose more than 6 of 16 digits, and
# the body velocity grows like the condition number, without bound at the singular shape.
CONDITION_LIMIT = 1e6

Derivative = namedtuple('Derivative', ['A', 'dA', 'M', 'dM'])
Derivative.__doc__ = (
    "A model's connection and its exact derivative in the model's frame (g_b, or a "
    "table's frame): A ``(..., 3, n)``, dA ``(..., n, 3, n)`` with dA[..., j, :, :] = "
    'dA / dr_j; the shape metric M ``(..., n, n)`` and dM ``(..., n, n, n)`` (dM[..., j] '
    '= dM / dr_j first), or None for a model without one.')


def require_mobile(chain):
    """Refuse a fixed chain: its base velocity is zero, it has no local connection."""
    if not chain.mobile:
        raise ModelError('the local connection needs chain.base mobile: a fixed chain does not '
                         'swim (its base velocity is zero)')


def pfaffian_connection(Omega):
    """
    Return A = Omega_xi^-1 Omega_r from the constraint rows Omega(r) ``(..., 3, 3 + n)``.

    Omega [xi_b; r_dot] = Omega_xi xi_b + Omega_r r_dot = 0 gives xi_b = -A r_dot.

    :return: ``(..., 3, n)``
    """
    Omega = np.asarray(Omega, dtype=float)
    return np.linalg.solve(Omega[..., :3], Omega[..., 3:])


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


def link_tensor_matrix(x, y, w):
    """Return diag(x, y, w) ``(..., 3, 3)``: a link's tensor in its medial frame."""
    x, y, w = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, w)))
    T = np.zeros(x.shape + (3, 3))
    T[..., 0, 0], T[..., 1, 1], T[..., 2, 2] = x, y, w
    return T


def locked_matrix(chain, T, r):
    """
    Return sum_i J_i^T T_i J_i ``(..., 3 + n, 3 + n)``: the T_i pulled back to [xi_b; r_dot].

    With T_i a link's inertia this is the locked inertia M(r) of the notes (the
    kinetic energy is 1/2 q_dot^T M q_dot); with T_i the drag D_i, minus it is the
    viscous Omega's square completion.  J_i is the notes' J_{g_i} (the readable chain).

    :param T: ``(N, 3, 3)``, each link's tensor in its medial frame
    :param r: joint values ``(..., n)``
    """
    J = chain.jacobians(np.asarray(r, dtype=float)).g          # (..., N, 3, 3 + n)
    return np.sum(np.swapaxes(J, -1, -2) @ T @ J, axis=-3)


def _joint_depth(chain):
    """Return each joint's distance from the base link, in joints (1: adjacent)."""
    L, b = chain.joint_link, chain.base_link
    return np.where(L > b, L - b, b - L + 1)


def link_tensor_rows(T):
    """
    Return the rows function of link tensors T_i ``(N, 3, 3)``: L_i = -(Ad^-1)^T T_i Ad^-1.

    dL_i / dr_j = -ad(sigma_ij)^T L_i - L_i ad(sigma_ij), from d Ad^-1 = -Ad^-1 ad(sigma).
    """
    def rows(Ad_inv_g, ad_sigma):
        L = -(np.swapaxes(Ad_inv_g, -1, -2) @ T @ Ad_inv_g)       # (..., N, 3, 3)
        L_ = L[..., None, :, :]
        return L, -np.swapaxes(ad_sigma, -1, -2) @ L_ - L_ @ ad_sigma
    return rows


def pfaffian_derivative(chain, rows, r, metric=False, valid=None):
    """
    Return the :class:`Derivative` of Omega = sum_i L_i [I, S_i] in g_b (module docstring).

    :param rows: ``rows(Ad_inv_g, ad_sigma) -> (L, dL)``, ``(..., N, 3, 3)`` and
        ``(..., N, n, 3, 3)``: the model's share of Omega per link and its derivative
    :param r: joint values ``(..., n)``
    :param metric: also M = sum_i (S_i - A)^T (-L_i) (S_i - A) and its derivative (link
        tensors only: -L_i is then K_i)
    :param valid: ``(...)`` booleans, shapes where Omega_xi may be inverted (the others
        give NaN), or None: all
    """
    r = np.asarray(r, dtype=float)
    S = chain.spatial_jacobians(r)                              # (..., N, 3, n)
    ad_sigma = se2.ad(np.swapaxes(S, -1, -2))                   # (..., N, n, 3, 3)
    L, dL = rows(se2.Ad_inv(chain.forward_kinematics(r).g), ad_sigma)
    depth = _joint_depth(chain)
    nearer = (depth[:, None] < depth[None, :]).astype(float)    # (n(j), n(k))
    dS = (ad_sigma @ S[..., None, :, :]) * nearer[:, None, :]   # (..., N, n(j), 3, n(k))
    Omega_xi, Omega_r = L.sum(axis=-3), (L @ S).sum(axis=-3)    # (..., 3, 3), (..., 3, n)
    if valid is not None:
        Omega_xi = np.where(valid[..., None, None], Omega_xi, np.eye(3))
    A = np.linalg.solve(Omega_xi, Omega_r)
    L_ = L[..., None, :, :]
    dOmega_r = (dL @ S[..., None, :, :] + L_ @ dS).sum(axis=-4)  # (..., n, 3, n)
    dA = np.linalg.solve(Omega_xi[..., None, :, :], dOmega_r - dL.sum(axis=-4) @ A[
        ..., None, :, :])
    if valid is not None:
        A = np.where(valid[..., None, None], A, np.nan)
        dA = np.where(valid[..., None, None, None], dA, np.nan)
    if not metric:
        return Derivative(A, dA, None, None)
    K, dK = -L, -dL
    Y = S - A[..., None, :, :]                                  # (..., N, 3, n)
    KY = K @ Y
    M = (np.swapaxes(Y, -1, -2) @ KY).sum(axis=-3)
    dY = dS - dA[..., None, :, :, :]                            # (..., N, n(j), 3, n)
    Y_ = Y[..., None, :, :]
    half = np.swapaxes(dY, -1, -2) @ KY[..., None, :, :]
    dM = (half + np.swapaxes(half, -1, -2)
          + np.swapaxes(Y_, -1, -2) @ dK @ Y_).sum(axis=-4)     # (..., n(j), n, n)
    return Derivative(A, dA, M, dM)


# -- the fast path -----------------------------------------------------------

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


def _joints(r):
    """Return joint values as an array, or a KinematicState as it is."""
    return r if isinstance(r, KinematicState) else np.asarray(r, dtype=float)


class LinkTensorConnection:
    """
    A and the shape metric of a chain whose links carry tensors T_i, on the core's tables.

    T_i = [[x_i, 0, d_i], [0, y_i, e_i], [d_i, e_i, w_i]] in g_i (d = e = 0: diagonal,
    the drag; a rigid body whose centre of mass is off g_i has d = -m c_y, e = m c_x).
    The same equations as :func:`locked_matrix` and
    :func:`pfaffian_connection`, rearranged: J_i = Ad^-1_{g_i} [I, S_i] with S_i the
    shape-induced spatial-velocity Jacobian of link i in g_b (sign_ij times joint j's
    screw s_j), so with the link's tensor in g_b, K_i = (Ad^-1_{g_i})^T T_i Ad^-1_{g_i},
    Omega = [sum_i K_i, sum_j C_j s_j] where C_j = sum_i sign_ij K_i, and the metric
    [-A; I]^T M [-A; I] = sum_i (S_i - A)^T K_i (S_i - A).  K_i has a closed form from
    the rows of Ad^-1_{g_i}: (u_x, u_y, -p_y), (-u_y, u_x, p_x), (0, 0, 1), with u the
    heading of g_i and p = conj(u) g_i, so its six entries are elementwise products on
    (..., N) arrays and the 3 x 3 solve is by the adjugate.  The off-diagonal d_i, e_i
    add d (r_0 r_2^T + r_2 r_0^T) + e (r_1 r_2^T + r_2 r_1^T) to K_i: (d c - e s) to K_02,
    (d s + e c) to K_12, 2 (e p_x - d p_y) to K_22; with every d_i = e_i = 0 these terms
    are skipped (the diagonal path).
    """

    def __init__(self, chain, x, y, w, scale=None, d=None, e=None):
        """
        Build it for a mobile chain; the tensors are kept in units of ``scale``.

        :param x: ``(N,)`` each link's T_00 (along the link); y T_11 (across), w T_22
        :param scale: a common unit of the tensors; default: their largest entry
        :param d: ``(N,)`` each link's T_02, or None (zero); e: T_12
        """
        require_mobile(chain)
        self.chain = chain
        # K is kept in units of the scale (A does not depend on a common scale; the
        # metric is scaled back), so that the adjugate's cubes cannot overflow.
        x, y, w = (np.asarray(v, dtype=float) for v in (x, y, w))
        self._scale = float(max(x.max(), y.max(), w.max()) if scale is None else scale)
        with np.errstate(all='ignore'):   # overflow: the models refuse it, in one line
            self._a, self._b, self._c = x / self._scale, y / self._scale, w / self._scale
            zero = np.zeros_like(x)
            self._d, self._e = (zero if v is None else np.asarray(v, dtype=float) / self._scale
                                for v in (d, e))
        # The general path only where a tensor has off-diagonal entries.
        self._offdiagonal = bool(np.any(self._d != 0.0) or np.any(self._e != 0.0))
        self._sign = chain.kernels.spatial_sign                          # (N, n)
        # Plain-Python copies for one configuration (local_connection_one).
        self._abc = list(zip(self._a.tolist(), self._b.tolist(), self._c.tolist()))
        self._de = list(zip(self._d.tolist(), self._e.tolist()))
        self._joint_links = chain.joint_link.tolist()
        self._zeros = [0.0] * chain.n

    # The frame A and its derivative are in: None, the base link's g_b.
    frame = None

    def tensors(self):
        """Return the link tensors T_i ``(N, 3, 3)`` in g_i, in units of the scale."""
        T = link_tensor_matrix(self._a, self._b, self._c)
        T[:, 0, 2] = T[:, 2, 0] = self._d
        T[:, 1, 2] = T[:, 2, 1] = self._e
        return T

    def derivative(self, r, metric=False):
        """
        Return the :class:`Derivative` in g_b: A, dA / dr (and the metric and its derivative).

        The readable equations of :func:`pfaffian_derivative` on this connection's tensors.

        :param r: joint values ``(..., n)``
        """
        d = pfaffian_derivative(self.chain, link_tensor_rows(self.tensors()), r, metric)
        if not metric:
            return d
        return Derivative(d.A, d.dA, self._scale * d.M, self._scale * d.dM)

    def finite_at_rest(self):
        """Return True when A and the metric are finite at the straight shape (no overflow)."""
        with np.errstate(all='ignore'):
            try:
                A, M = self.metric(np.zeros(self.chain.n))
                return bool(np.all(np.isfinite(A)) and np.all(np.isfinite(M)) and all(
                    math.isfinite(a) for row in self.local_connection_one(self._zeros)
                    for a in row))
            except ArithmeticError:
                return False

    def refuse_unless_finite(self, tensors, parameters, what):
        """
        Raise unless the link tensors are finite and so is A at the straight shape.

        Finite but extreme parameters (1e308, lengths of 1e-300) make the tensors
        overflow or vanish for every shape: refused once, not once per message.

        :param tensors: the link tensors the model was built from
        :param parameters: the model's parameters and their values, as said in the error
        :param what: the tensors' name in the error
        :raises ModelError: naming them
        """
        if not np.all(np.isfinite(tensors)) or not self.finite_at_rest():
            raise ModelError(
                f'{parameters} and chain.link_lengths {self.chain.link_lengths.tolist()}: the '
                f'local connection is not finite even at the straight shape (the {what} '
                'overflow or vanish)')

    def _tables(self, r):
        """
        Return K's six entries (6, ..., N) and the joint screws s (3, ..., n) at joints r.

        The entries are K_00, K_01, K_02, K_11, K_12, K_22 of the symmetric K_i; the
        screws (v_x, v_y, omega) of joint j in g_b (revolute: -i f_j, prismatic: u_j).
        """
        chain = self.chain
        if isinstance(r, KinematicState):
            # One configuration's poses, as propagated for its update.
            _, u, f, g, _ = r.arrays()
            ig = 1j * g
            screws = np.where(chain.revolute == 1.0, -1j * f[chain.joint_link],
                              u[chain.joint_link] * chain.kernels.link_prismatic[chain.joint_link])
        else:
            kernels = chain.kernels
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
        if self._offdiagonal:
            d, e = self._d, self._e
            K[2] += d * c - e * s
            K[4] += d * s + e * c
            K[5] += 2.0 * (e * p_x - d * p_y)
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
        offdiagonal, off = self._offdiagonal, iter(self._de)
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
            if offdiagonal:
                t02, t12 = next(off)
                x2 += t02 * cos - t12 * sin
                x4 += t02 * sin + t12 * cos
                x5 += 2.0 * (t12 * p_x - t02 * p_y)
            prefix.append((x0, x1, x2, x3, x4, x5))
        total = prefix[-1]
        b_link = chain.base_link
        columns = []
        for L, (s0, s1, s2) in zip(self._joint_links, chain.kernels.screws_one(e, z)):
            if L > b_link:
                C = [t - q for t, q in zip(total, prefix[L])]
            else:
                C = [-q for q in prefix[L]]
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
        Return (A, M): the connection in g_b ``(..., 3, n)`` and the shape metric ``(..., n, n)``.

        M = [-A; I]^T (sum_i J_i^T T_i J_i) [-A; I]: the viscous model's power metric,
        or the inertial models' M_r (twice the kinetic energy per r_dot^2).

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

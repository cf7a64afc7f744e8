"""
The virtual chassis (Rollinson & Choset): a body frame on the principal axes of the shape.

Positions are complex x + i y in the base link's medial frame g_b, as in kernels.py.
With p_i the medial points, w_i the mass fractions and z_i = p_i - c about the
mean c = sum_i w_i p_i, the second moment's anisotropy is the complex number

    Q = sum_i w_i z_i^2 = (S_xx - S_yy) + 2 i S_xy,

so the major principal axis is at theta = arg(Q) / 2 = atan2(2 S_xy, S_xx - S_yy) / 2,
turned by pi when needed so that x points from tail to head: the projection
s = Re(conj(e^{i theta}) (p_head - p_tail)) is positive (tail: the first link's medial
point, head: the last's).  beta = (c, theta) in g_b.

Derivatives are exact: joint j moves p_i with the point velocity V_ij = v_ij + i omega_ij p_i
of link i's spatial velocity sigma_ij = (v_ij, omega_ij) (the chain's spatial Jacobian),
so dc = sum_i w_i V_ij, dQ = 2 sum_i w_i z_i (V_ij - dc), dtheta = Im(dQ / Q) / 2, and
beta's spatial velocity is (dc - i dtheta c, dtheta).

Undefined shapes: theta is undefined where Q = 0 (an isotropic moment: a chain curled
into a regular polygon) and its sign where s = 0 (a U whose ends lie across the major
axis).  Near them theta moves like 1 / |Q| and flips with s, so beta is refused within
the thresholds :data:`ISOTROPY_LIMIT` (|Q| / tr S, dimensionless in [0, 1]) and
:data:`SIGN_LIMIT` (|s| / chain length): :meth:`PrincipalAxes.defined` says where, and
:func:`chassis_one` (the per-message form) says why.
"""

from cmath import rect
import math

import numpy as np

from planar_kinematics.core.threads import single_threaded_blas

PRINCIPAL_AXES = 'principal_axes'
# |Q| / tr(S) below this: the orientation's rate is more than 10^3 times that of a
# well-separated shape, so theta is refused (a regular polygon has 0).
ISOTROPY_LIMIT = 1e-3
# |s| / (sum of link lengths) below this: the tail-to-head sign is refused (a U has 0).
SIGN_LIMIT = 1e-3


def chassis(p, weights, P=None):
    """
    Return the pose (c, theta) of the chassis of points p, and its spatial velocity given P.

    The formula of this module on arrays, for a body-frame kind to call with its own
    medial points and point velocities (batch or per joint).

    :param p: medial points, complex ``(..., N)``
    :param weights: mass fractions ``(N,)``
    :param P: point velocities of the medial points, complex ``(..., N)`` or, per joint,
        ``(..., n, N)`` (p broadcast against them)
    :return: (c, theta, Q, tr S, |s|) ``(...)`` each, and with P also (v, omega) of
        beta's spatial velocity (v complex), shaped like P without its last axis
    """
    w = weights
    c = p @ w                                                       # (...,)
    z = p - c[..., None]
    Q = (z * z) @ w
    trace = (np.abs(z) ** 2) @ w
    theta = 0.5 * np.angle(Q)
    s = np.real(np.exp(-1j * theta) * (p[..., -1] - p[..., 0]))
    theta = np.where(s < 0.0, theta + np.pi, theta)
    if P is None:
        return c, theta, Q, trace, np.abs(s)
    extra = P.ndim - p.ndim                                         # 1 for per-joint columns
    z_, c_, Q_ = (x.reshape(x.shape[:p.ndim - 1] + (1,) * extra + x.shape[p.ndim - 1:])
                  for x in (z, c[..., None], Q[..., None]))
    dc = P @ w
    dQ = 2.0 * ((z_ * (P - dc[..., None])) @ w)
    with np.errstate(invalid='ignore', divide='ignore'):
        omega = 0.5 * np.imag(dQ / Q_[..., 0])
    return c, theta, Q, trace, np.abs(s), dc - 1j * omega * c_[..., 0], omega


def chassis_one(weights, points, point_velocities, length):
    """
    Return the chassis of one configuration in plain Python, or why it is undefined.

    The formula of :func:`chassis` on Python numbers, for the per-message path.

    :param weights: N mass fractions
    :param points: N medial points (complex)
    :param point_velocities: their N velocities (complex) in the same coordinates
    :param length: the chain's length (the unit of the sign's projection)
    :return: (c, theta, v, omega): the pose and spatial velocity of beta (c, v complex);
        or, within :data:`ISOTROPY_LIMIT` or :data:`SIGN_LIMIT` of an undefined shape,
        a string saying which condition failed and by how much
    """
    c = sum(w * p for w, p in zip(weights, points))
    zs = [p - c for p in points]
    Q = sum(w * q * q for w, q in zip(weights, zs))
    trace = sum(w * (q.real * q.real + q.imag * q.imag) for w, q in zip(weights, zs))
    isotropy = abs(Q) / trace if trace > 0.0 else 0.0
    if isotropy < ISOTROPY_LIMIT:
        return (f"the medial points' second moment is isotropic (|Q| / tr S = {isotropy:.3g}"
                f' < ISOTROPY_LIMIT = {ISOTROPY_LIMIT:g}): no orientation')
    theta = 0.5 * math.atan2(Q.imag, Q.real)
    s = ((points[-1] - points[0]) * rect(1.0, -theta)).real
    if abs(s) < SIGN_LIMIT * length:
        return (f'the tail-to-head projection on the major axis vanishes (|s| / length = '
                f'{abs(s) / length:.3g} < SIGN_LIMIT = {SIGN_LIMIT:g}): no sign')
    if s < 0.0:
        theta += math.pi
    dc = sum(w * p for w, p in zip(weights, point_velocities))
    dQ = 2.0 * sum(w * q * (p - dc) for w, q, p in zip(weights, zs, point_velocities))
    omega = 0.5 * (dQ / Q).imag
    return c, theta, dc - 1j * omega * c, omega


class PrincipalAxes:
    """beta(r) on the principal axes of a chain's mass-weighted medial points."""

    def __init__(self, chain):
        """Build it for a chain (mobile or fixed: the points are in its reference frame)."""
        self.chain = chain
        masses = chain.link_masses / chain.link_masses.max()
        self.weights = masses / masses.sum()
        self.length = float(np.sum(chain.link_lengths))

    def _points(self, r):
        g = self.chain.forward_kinematics(r).g                      # (..., N, 3)
        return g[..., 0] + 1j * g[..., 1]

    @single_threaded_blas
    def beta(self, r):
        """
        Return the pose (x, y, theta) ``(..., 3)`` of the chassis in the chain's reference frame.

        :param r: joint values ``(..., n)``
        """
        c, theta, _, _, _ = chassis(self._points(np.asarray(r, dtype=float)), self.weights)
        return np.stack([c.real, c.imag, theta], axis=-1)

    @single_threaded_blas
    def conditioning(self, r):
        """
        Return (|Q| / tr S, |s| / chain length) ``(...,)`` each: both 0 where beta is undefined.

        :param r: joint values ``(..., n)``
        """
        _, _, Q, trace, s = chassis(self._points(np.asarray(r, dtype=float)), self.weights)
        with np.errstate(invalid='ignore', divide='ignore'):
            isotropy = np.where(trace > 0.0, np.abs(Q) / trace, 0.0)
        return isotropy, s / self.length

    def defined(self, r):
        """Return where beta is defined: both conditioning numbers above their limits."""
        isotropy, sign = self.conditioning(r)
        return (isotropy >= ISOTROPY_LIMIT) & (sign >= SIGN_LIMIT)

    @single_threaded_blas
    def spatial_jacobian(self, r):
        """
        Return (beta, its spatial velocity per unit r_dot ``(..., 3, n)``), as BodyFrame does.

        Column j is (v_x, v_y, omega) of beta in the reference frame's coordinates.
        Where beta is undefined (:meth:`defined`) the values are not meaningful.
        """
        r = np.asarray(r, dtype=float)
        p = self._points(r)
        S = np.swapaxes(self.chain.spatial_jacobians(r), -3, -1)    # (..., n, 3, N)
        # Joint j moves medial point i at v_ij + i omega_ij p_i.
        P = (S[..., 0, :] + 1j * S[..., 1, :]) + 1j * S[..., 2, :] * p[..., None, :]
        c, theta, _, _, _, v, omega = chassis(p, self.weights, P)
        beta = np.stack([c.real, c.imag, theta], axis=-1)
        return beta, np.stack([v.real, v.imag, omega], axis=-2)

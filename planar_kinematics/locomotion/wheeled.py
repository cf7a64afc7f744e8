"""
The nonholonomic model: a kinematic snake, links on passive wheels that cannot slip sideways.

As GeometricSystemPlotter's ``Nonholonomic_connection_discrete``:

- each link named in ``physics.wheels`` rides on a passive wheel pair at its
  medial point g_i: its lateral body velocity is zero, (0, 1, 0) J_i [xi_b; r_dot] = 0
  (J_i the notes' J_{g_i});
- exactly three such rows fix xi_b: they are the Pfaffian Omega(r)
  (:func:`constraint_matrix`) and the shared step gives A = Omega_xi^-1 Omega_r
  (:func:`local_connection`);
- where the three wheel axles meet in one point (or are parallel, as for the straight
  three-link snake) Omega_xi is singular and the shape does not fix xi: such shapes,
  with a condition number above
  :data:`~planar_kinematics.locomotion.pfaffian.CONDITION_LIMIT`
  (:func:`condition_number`), are refused (:class:`SingularShape`).

No energy: the wheels do no work and the model has no metric.  The functions are the
readable formulation; :class:`Connection` is the fast path (the rows of Ad^-1_{g_i}
on the core's tables), and the tests hold the two equal.
"""

from dataclasses import dataclass
import math

import numpy as np

from planar_kinematics.core.kernels import heading_of_half
from planar_kinematics.core.state import KinematicState
from planar_kinematics.locomotion.errors import ModelError
from planar_kinematics.locomotion.pfaffian import (CONDITION_LIMIT, connection_in_body_frame,
                                                   pfaffian_connection, pfaffian_derivative,
                                                   require_mobile, SingularShape)

WHEELED = 'wheeled'
WHEELS_NEEDED = 3


@dataclass(frozen=True)
class Wheels:
    """Validated wheel placement: the 0-based indices of the three wheeled links."""

    links: tuple
    model = WHEELED
    energy_output = None    # the wheels do no work: no power, no kinetic energy

    @classmethod
    def from_description(cls, chain, wheels):
        """
        Validate ``physics.wheels``: three distinct link names of a mobile chain.

        :param wheels: link names (an empty list or None: none)
        :raises ModelError: naming physics.wheels (under-determined, over-constrained,
            a name that is not a link, a name given twice)
        """
        names = list(wheels or [])
        if not all(isinstance(name, str) for name in names):
            raise ModelError(f'physics.wheels = {names!r}: expected a list of link names')
        for name in names:
            if name not in chain.link_names:
                raise ModelError(f'physics.wheels = {names}: {name!r} is not a link of '
                                 f'chain.link_names {list(chain.link_names)}')
            if names.count(name) > 1:
                raise ModelError(f'physics.wheels = {names}: {name!r} is named twice')
        if len(names) < WHEELS_NEEDED:
            raise ModelError(f'physics.wheels = {names}: {len(names)} wheeled link(s) leave the '
                             'body velocity under-determined: name exactly three links')
        if len(names) > WHEELS_NEEDED:
            raise ModelError(f'physics.wheels = {names}: {len(names)} wheeled links make the '
                             'chain over-constrained (it could not change shape freely): name '
                             'exactly three links')
        return cls(tuple(chain.link_names.index(name) for name in names))

    def cache_items(self):
        """Return what a min_perturbation table depends on besides the chain."""
        return (WHEELED, self.links)

    def connection(self, chain):
        """Return the fast :class:`Connection` of this model on ``chain``."""
        return Connection(chain, self)


def physics(chain, model=WHEELED, wheels=None, **_):
    """Return the validated :class:`Wheels` (other models' options ignored)."""
    return Wheels.from_description(chain, wheels)


# -- the model, one equation per function ------------------------------------

def constraint_matrix(chain, wheels, r):
    """
    Return Omega(r) ``(..., 3, 3 + n)``: row k, the lateral velocity of wheeled link k's g_i.

    :param r: joint values ``(..., n)``
    """
    require_mobile(chain)
    J = chain.jacobians(np.asarray(r, dtype=float)).g          # (..., N, 3, 3 + n)
    return J[..., list(wheels.links), 1, :]


def local_connection(chain, wheels, r):
    """
    Return A(r) = Omega_xi^-1 Omega_r: xi_b = -A r_dot keeps every wheel from slipping.

    :return: ``(..., 3, n)``; at a singular shape numpy's solve raises or gives inf
    """
    return pfaffian_connection(constraint_matrix(chain, wheels, r))


def condition_number(chain, Omega_xi):
    """
    Return the 1-norm condition number of Omega_xi ``(..., 3, 3)`` (moment column per length).

    Scaling the third column by the chain's length makes the number the same in metres
    or millimetres; a singular matrix gives inf.
    """
    scaled = np.array(Omega_xi, dtype=float)
    scaled[..., 2] /= float(np.sum(chain.link_lengths))
    with np.errstate(all='ignore'):
        return np.linalg.cond(scaled, 1)


# -- the fast path -----------------------------------------------------------

def _inverse(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """Return (the adjugate's nine entries, the determinant) of a 3 x 3; arrays or floats."""
    a00, a01, a02 = m11 * m22 - m12 * m21, m02 * m21 - m01 * m22, m01 * m12 - m02 * m11
    a10, a11, a12 = m12 * m20 - m10 * m22, m00 * m22 - m02 * m20, m02 * m10 - m00 * m12
    a20, a21, a22 = m10 * m21 - m11 * m20, m01 * m20 - m00 * m21, m00 * m11 - m01 * m10
    det = m00 * a00 + m01 * a10 + m02 * a20
    return (a00, a01, a02, a10, a11, a12, a20, a21, a22), det


def _norm_1(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """Return the 1-norm (largest column sum of absolute values) of a 3 x 3."""
    return np.maximum(np.maximum(abs(m00) + abs(m10) + abs(m20), abs(m01) + abs(m11) + abs(m21)),
                      abs(m02) + abs(m12) + abs(m22))


class Connection:
    """
    The wheeled connection on the core's tables.

    The lateral row of J_i = Ad^-1_{g_i} [I, S_i] is w_i [I, S_i] with w_i = (-u_y, u_x,
    p_x) the second row of Ad^-1_{g_i} (u the heading of g_i, p = conj(u) g_i), so
    Omega_xi has rows w_i and Omega_r[i, j] = sign_ij w_i . s_j, s_j joint j's screw in
    g_b.  The 3 x 3 solve is by the adjugate, and its 1-norm condition number (the
    moment column in chain lengths) from the same adjugate.
    """

    energy_output = None
    frame = None    # A and its derivative are in g_b

    def __init__(self, chain, wheels):
        """
        Build it for a mobile chain.

        :param wheels: :class:`Wheels`
        """
        require_mobile(chain)
        self.chain, self.wheels = chain, wheels
        self._links = list(wheels.links)
        self._sign = chain.kernels.spatial_sign[self._links]            # (3, n)
        self._sign_list = self._sign.tolist()
        self._length = float(np.sum(chain.link_lengths))
        self._zeros = [0.0] * chain.n

    def local_connection(self, r):
        """
        Return A(r) ``(..., 3, n)`` in g_b; NaN at shapes with a condition number above the limit.

        :param r: joint values ``(..., n)``
        """
        A, condition = self.local_connection_and_condition(r)
        return np.where((condition <= CONDITION_LIMIT)[..., None, None], A, np.nan)

    def local_connection_and_condition(self, r):
        """Return (A ``(..., 3, n)``, the condition number ``(...)``) in g_b."""
        A, condition, _ = self.solve(r)
        return A, condition

    def solve(self, r):
        """
        Return (A, the condition number, det Omega_xi) at joint values ``(..., n)``.

        The determinant's sign tells the sides of the singular set apart: a path of
        shapes along which it changes sign crosses it.
        """
        r = np.asarray(r, dtype=float)
        kernels = self.chain.kernels
        u = heading_of_half(np.tan(kernels.half_angles(r)))
        ig, screws = kernels.i_medial(u, r)                       # (..., N), (..., n)
        u_w = u[..., self._links]
        p_x = (np.conj(u_w) * ig[..., self._links]).imag          # Re(conj(u) g)
        w = (-u_w.imag, u_w.real, p_x)                            # each (..., 3)
        s = (screws.real, screws.imag, np.broadcast_to(self.chain.revolute, screws.shape))
        W = [w[c][..., k] for k in range(3) for c in range(3)]
        # Omega_r[k, j] = sign_kj (w_k . s_j): (..., n) per wheel k.
        R = [self._sign[k] * (w[0][..., k, None] * s[0] + w[1][..., k, None] * s[1]
                              + w[2][..., k, None] * s[2]) for k in range(3)]
        with np.errstate(all='ignore'):
            inverse, det = _inverse(*W)
            rows = [sum(inverse[3 * k + m][..., None] * R[m] for m in range(3))
                    / det[..., None] for k in range(3)]
            A = np.stack(rows, axis=-2)
            L = self._length
            scaled = list(W)
            scaled[2], scaled[5], scaled[8] = W[2] / L, W[5] / L, W[8] / L
            inverse_scaled = list(inverse[:6]) + [x * L for x in inverse[6:]]
            condition = _norm_1(*scaled) * _norm_1(*inverse_scaled) / np.abs(det)
        condition = np.where(np.isfinite(condition), condition, np.inf)
        return A, condition, det

    def local_connection_one(self, r):
        """
        Return A(r) of one configuration as 3 rows of n floats: the node's per-message path.

        :param r: n joint values, or the :class:`KinematicState` of one configuration
            (its poses are used: nothing is propagated again)
        :raises SingularShape: where the wheels do not fix xi (condition above the limit)
        """
        chain = self.chain
        if isinstance(r, KinematicState):
            e, z = r.e, r.z
        else:
            e, z = chain.kernels.propagate(r, self._zeros)[:2]
        screws = chain.kernels.screws_one(e, z)
        W, R = [], []
        for i, signs in zip(self._links, self._sign_list):
            u, g = e[i], z[i]
            w0, w1, w2 = -u.imag, u.real, (u.conjugate() * g).real
            W += [w0, w1, w2]
            R.append([sign * (w0 * s0 + w1 * s1 + w2 * s2)
                      for sign, (s0, s1, s2) in zip(signs, screws)])
        inverse, det = _inverse(*W)
        L = self._length
        norm = max(abs(W[0]) + abs(W[3]) + abs(W[6]), abs(W[1]) + abs(W[4]) + abs(W[7]),
                   (abs(W[2]) + abs(W[5]) + abs(W[8])) / L)
        norm_inverse = max(abs(inverse[0]) + abs(inverse[3]) + abs(inverse[6]) * L,
                           abs(inverse[1]) + abs(inverse[4]) + abs(inverse[7]) * L,
                           abs(inverse[2]) + abs(inverse[5]) + abs(inverse[8]) * L)
        if det == 0.0 or not math.isfinite(det):
            raise SingularShape(r, math.inf, CONDITION_LIMIT)
        condition = norm * norm_inverse / abs(det)
        if not condition <= CONDITION_LIMIT:
            raise SingularShape(r, condition, CONDITION_LIMIT)
        return [[(inverse[3 * k] * R[0][j] + inverse[3 * k + 1] * R[1][j]
                  + inverse[3 * k + 2] * R[2][j]) / det for j in range(chain.n)]
                for k in range(3)]

    def derivative(self, r, metric=False):
        """
        Return the :class:`~planar_kinematics.locomotion.pfaffian.Derivative` in g_b.

        Omega = sum_i W_i Ad^-1_{g_i} [I, S_i], W_i putting wheeled link i's lateral row
        into its row of Omega (zero for the other links), so L_i = W_i Ad^-1_{g_i} and
        dL_i / dr_j = -L_i ad(sigma_ij).  A and dA are NaN at the singular shapes (a
        condition number above the limit, as :meth:`local_connection`); no metric.

        :param r: joint values ``(..., n)``
        :param metric: ignored: M and dM are None (the wheels do no work)
        """
        W = np.zeros((self.chain.N, 3, 3))
        for k, link in enumerate(self._links):
            W[link, k, 1] = 1.0

        def rows(Ad_inv_g, ad_sigma):
            L = W @ Ad_inv_g
            return L, -L[..., None, :, :] @ ad_sigma

        _, condition, _ = self.solve(r)
        return pfaffian_derivative(self.chain, rows, r, valid=condition <= CONDITION_LIMIT)

    def singular_margin(self, r):
        """
        Return (det Omega_xi / L, its gradient ``(..., n)``): how far shapes are from singular.

        The determinant of the constraint rows with the moment column in chain lengths
        L: zero on the singular set, of one sign on each side of it (0.1 is a
        condition number of about 40 on the three-link snake).  The gradient is a
        central difference (step 1e-6 rad), exact to ~1e-10.

        :param r: joint values ``(..., n)``
        """
        r = np.asarray(r, dtype=float)
        L, h = self._length, 1e-6
        columns = []
        for j in range(self.chain.n):
            step = np.zeros(self.chain.n)
            step[j] = h
            columns.append((self.solve(r + step)[2] - self.solve(r - step)[2]) / (2.0 * h * L))
        return self.solve(r)[2] / L, np.stack(columns, axis=-1)

    def in_body_frame(self, body_frame, r):
        """Return A_beta (..., 3, n) in a body frame (xi_beta = -A_beta r_dot); NaN if singular."""
        return connection_in_body_frame(body_frame, r, self.local_connection(r))

    def metric(self, r):
        """Refuse to give a metric: the wheeled model has none (its wheels do no work)."""
        raise ModelError('physics.model = wheeled has no metric: its wheels do no work (no '
                         'power, no kinetic energy)')

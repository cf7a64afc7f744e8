"""
The single-configuration update, vectorised over messages operation for operation.

:meth:`~planar_kinematics.core.body_frame.BodyFrame.update` (on
:meth:`~planar_kinematics.core.chain.Chain.propagate`) is what the node publishes.
The table batch path (:func:`~planar_kinematics.core.body_frame.body_velocities`)
gives the same twists to about 1e-16 but not to the bit: its matrix products
add the links' terms in another order and its headings come from tan(theta / 2)
rather than cos and sin.  The bag tool promises the node's numbers to the bit,
so it batches this module instead: the same recursion over links, each step
applied to arrays of M configurations, every Python float and complex
operation of the single path written out as the IEEE operations CPython
performs (CPython <= 3.13 promotes a float operand of a complex operation to
``complex(x, 0.0)``; ``sum`` of products is a left fold from 0).  Complex
values are pairs (re, im) of float arrays.  Property tests hold the two paths
equal bit for bit on random chains, body frames and inputs.
"""

import math

import numpy as np

from planar_kinematics.core.body_frame import CENTERED, COM_MEAN, LINK
from planar_kinematics.core.chain import POINTS


def _elementwise(function):
    """Return ``function`` of Python floats applied to an array, element by element."""
    def apply(x):
        x = np.asarray(x, dtype=float)
        return np.fromiter(map(function, x.ravel().tolist()), float, x.size).reshape(x.shape)
    return apply


def libm_trig(cos=np.cos, sin=np.sin):
    """
    Return (cos, sin) over arrays that give the bits of math.cos and math.sin.

    numpy's float64 cos and sin call the C library here, as CPython's math does;
    where a numpy build has its own (SIMD) versions, that differ in the last bit,
    the lockstep falls back to math's, element by element (slower, same bits).
    """
    x = np.concatenate([np.linspace(-40.0, 40.0, 8001), [1e-300, -2.5e-8, 1e5, 1e22, -3e9]])
    for ours, theirs in ((cos, math.cos), (sin, math.sin)):
        if ours(x).tobytes() != np.array([theirs(v) for v in x.tolist()]).tobytes():
            return _elementwise(math.cos), _elementwise(math.sin)
    return cos, sin


_cos, _sin = libm_trig()
ONE = (1.0, 0.0)
IMAG = (0.0, 1.0)   # 1j
MINUS_I = (-0.0, -1.0)   # -1j: the negation of (0.0, 1.0)


def _c(value):
    """Return a Python number as the pair CPython's complex arithmetic promotes it to."""
    value = complex(value)
    return value.real, value.imag


def _add(a, b):
    return a[0] + b[0], a[1] + b[1]


def _sub(a, b):
    return a[0] - b[0], a[1] - b[1]


def _mul(a, b):
    # CPython's _Py_c_prod.
    return a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]


def _real(x):
    """Return a float (array) promoted to complex, as CPython does for mixed operations."""
    return x, 0.0


def _rect(q):
    """Return cmath.rect(1.0, q) for finite q: (cos q, sin q), (1.0, q) at q == 0."""
    return _cos(q), _sin(q)   # cos(+-0) = 1, sin(+-0) = +-0: the same as rect's branch


def _conj(a):
    return a[0], -a[1]


def _fold(terms):
    """Return CPython's sum(terms) of complex pairs: 0 + t_0 + t_1 + ... from the left."""
    total = (0.0, 0.0)
    for term in terms:
        total = _add(total, term)
    return total


def _fold_real(terms):
    """Return sum(terms) of floats as a left fold from 0 (see body_frame._sum_products)."""
    total = 0.0
    for term in terms:
        total = total + term
    return total


class Lockstep:
    """The per-message update of one body frame, over arrays of configurations."""

    def __init__(self, body_frame):
        """Take the constants the single path uses, computed the way it computes them."""
        chain = body_frame.chain
        self.body_frame = body_frame
        self.chain = chain
        self.half = (0.5 * chain.link_lengths).tolist()
        self.ihalf = [_c(1j * h) for h in self.half]
        self.revolute = [bool(x) for x in chain.revolute]
        theta_0 = 0.0 if chain.mobile else float(chain.base_pose[2])
        self.theta_0 = theta_0
        self.base_heading = _c(complex(math.cos(theta_0), math.sin(theta_0)))
        self.origin = (0.0, 0.0) if chain.mobile else _c(
            complex(chain.base_pose[0], chain.base_pose[1]))
        self.weights = body_frame.weights.tolist()
        offset = [float(x) for x in body_frame.offset]
        self.offset = offset
        self.offset_turn = _c(complex(math.cos(offset[2]), -math.sin(offset[2])))

    def propagate(self, r, r_dot, xi_b=None):
        """
        Return Chain.propagate's (e, z, theta, v, omega) for M configurations.

        :param r: (M, n) joint values
        :param r_dot: (M, n) joint rates
        :param xi_b: (M, 3) body velocity of g_b, or None for zero
        :return: lists over links of pairs (e, z, v) and arrays (theta, omega), (M,) each
        """
        chain, half, ihalf, revolute = self.chain, self.half, self.ihalf, self.revolute
        N, M = chain.N, r.shape[0]
        zero = np.zeros(M)
        e, z, theta = [ONE] * N, [(0.0, 0.0)] * N, [0.0] * N
        v, omega = [(0.0, 0.0)] * N, [0.0] * N
        if chain.mobile:
            b = chain.base_link
            if xi_b is None:
                v0, w0 = (zero, zero), zero
            else:
                v0, w0 = (xi_b[:, 0], xi_b[:, 1]), xi_b[:, 2]
            v[b], omega[b] = v0, w0
            first, ee, zz, t = b + 1, ONE, (half[b], 0.0), 0.0
            vv, w = _add(v0, _mul(_real(w0), ihalf[b])), w0
        else:
            first, ee, zz, t = 0, self.base_heading, self.origin, self.theta_0
            vv, w = (0.0, 0.0), 0.0
        joint = -1 if chain.mobile else 0
        for i in range(first, N):
            j = i + joint
            q = r[:, j]
            if revolute[j]:
                c = _rect(q)
                w = w + r_dot[:, j]
                vv, ee, t = _mul(vv, _conj(c)), _mul(ee, c), t + q
            else:
                vv = _add(vv, _add(_real(r_dot[:, j]), _mul(_real(w * q), IMAG)))
                zz = _add(zz, _mul(ee, _real(q)))
            step_v, step_z = _mul(_real(w), ihalf[i]), _mul(ee, _real(half[i]))
            vv, zz = _add(vv, step_v), _add(zz, step_z)
            e[i], z[i], theta[i], v[i], omega[i] = ee, zz, t, vv, w
            vv, zz = _add(vv, step_v), _add(zz, step_z)
        if chain.mobile:
            ee, zz, t, w = ONE, (-half[b], 0.0), 0.0, w0
            vv = _sub(v0, _mul(_real(w0), ihalf[b]))
            for i in range(b - 1, -1, -1):
                q = r[:, i]
                if revolute[i]:
                    c = _rect(q)
                    w = w - r_dot[:, i]
                    vv, ee, t = _mul(vv, c), _mul(ee, _conj(c)), t - q
                else:
                    vv = _sub(vv, _add(_real(r_dot[:, i]), _mul(_real(w * q), IMAG)))
                    zz = _sub(zz, _mul(ee, _real(q)))
                step_v, step_z = _mul(_real(w), ihalf[i]), _mul(ee, _real(half[i]))
                vv, zz = _sub(vv, step_v), _sub(zz, step_z)
                e[i], z[i], theta[i], v[i], omega[i] = ee, zz, t, vv, w
                vv, zz = _sub(vv, step_v), _sub(zz, step_z)
        return e, z, theta, v, omega

    def _beta_of_state(self, state, r, r_dot):
        """Return BodyFrame._beta_of_state's (zb, tb, vb, wb) for M configurations."""
        bf, e, z, theta, v, omega = (self.body_frame,) + tuple(state)
        if bf.kind == LINK or (bf.kind == CENTERED and bf.middle_joint is None):
            i, point = (bf.link, bf.point) if bf.kind == LINK else (bf.middle_link, 'medial')
            x = (POINTS.index(point) - 1) * self.half[i]
            zb, tb, wb = _add(z[i], _mul(e[i], _real(x))), theta[i], omega[i]
            vb = _add(v[i], _mul(_mul(IMAG, _real(wb)), _real(x)))
        elif bf.kind == CENTERED:
            k, j = bf.middle_link, bf.middle_joint
            x = self.half[k]
            zb, tb, wb = _add(z[k], _mul(e[k], _real(x))), theta[k], omega[k]
            vb = _add(v[k], _mul(_mul(IMAG, _real(wb)), _real(x)))
            q, q_dot = 0.5 * r[:, j], 0.5 * r_dot[:, j]
            if self.revolute[j]:
                vb = _mul(vb, (_cos(q), -_sin(q)))
                tb, wb = tb + q, wb + q_dot
            else:
                vb = _add(vb, _add(_real(q_dot), _mul(_mul(IMAG, _real(wb)), _real(q))))
                zb = _add(zb, _mul(e[k], _real(q)))
        elif bf.kind == COM_MEAN:
            w = self.weights
            zb = _fold(_mul(_real(w_i), z_i) for w_i, z_i in zip(w, z))
            tb = _fold_real(w_i * t_i for w_i, t_i in zip(w, theta))
            wb = _fold_real(w_i * o_i for w_i, o_i in zip(w, omega))
            vb = _mul(_fold(_mul(_real(w_i), _mul(e_i, v_i)) for w_i, e_i, v_i in zip(w, e, v)),
                      _rect(-tb))
        if bf.has_offset:
            o = (self.offset[0], self.offset[1])
            zb = _add(zb, _mul((_cos(tb), _sin(tb)), o))
            vb = _mul(_add(vb, _mul(_mul(IMAG, _real(wb)), o)), self.offset_turn)
            tb = tb + self.offset[2]
        return zb, tb, vb, wb

    def update(self, r, r_dot, xi, input_frame='base', points=POINTS):
        """
        Return BodyFrame.update's twists for M configurations, to the bit.

        :param r: (M, n) joint values
        :param r_dot: (M, n) joint rates
        :param xi: (M, 3) input body velocities (ignored for a fixed chain)
        :param input_frame: ``'base'`` or ``'body'``, as for BodyFrame.update
        :param points: the link points to give
        :return: ({point: (M, N, 3)}, (M, 3) of beta); rows with a non-finite
            intermediate may hold anything non-finite (the single path may raise there)
        """
        chain = self.chain
        M = r.shape[0]
        with np.errstate(all='ignore'):
            if chain.mobile and input_frame == 'body':
                zb, tb, vb, wb = self._beta_of_state(self.propagate(r, r_dot), r, r_dot)
                w_b = xi[:, 2] - wb
                v_b = _sub(_mul((_cos(tb), _sin(tb)), _sub((xi[:, 0], xi[:, 1]), vb)),
                           _mul(_mul(IMAG, _real(w_b)), zb))
                xi = np.stack([v_b[0], v_b[1], w_b], axis=-1)
            state = self.propagate(r, r_dot, xi if chain.mobile else None)
            _, _, vb, wb = self._beta_of_state(state, r, r_dot)
            _, _, _, v, omega = state
            links = {}
            for point in points:
                out = np.empty((M, chain.N, 3))
                for i, (v_i, w_i) in enumerate(zip(v, omega)):
                    if point != 'medial':
                        sign = IMAG if point == 'distal' else MINUS_I
                        v_i = _add(v_i, _mul(_mul(sign, _real(w_i)), _real(self.half[i])))
                    out[:, i, 0], out[:, i, 1], out[:, i, 2] = v_i[0], v_i[1], w_i
                links[point] = out
            beta = np.empty((M, 3))
            beta[:, 0], beta[:, 1], beta[:, 2] = vb[0], vb[1], wb
        return links, beta

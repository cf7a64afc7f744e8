"""
The planar rigid-body group SE(2), its Lie algebra and the lifted actions.

Poses are (x, y, theta), twists and body velocities are (v_x, v_y, omega); the
homogeneous matrix of (x, y, theta) is [[R(theta), (x, y)], [0, 0, 1]].
Every function takes arrays with any leading batch axes: poses ``(..., 3)``,
matrices ``(..., 3, 3)``.  Composition adds angles without wrapping them, so
cumulative joint angles stay unwrapped; only :func:`log` wraps to (-pi, pi].

Names follow Hatton & Choset, ch. 2: ``T_eL_g`` is the left lifted action
T_e L_g (body velocity -> g_dot), ``T_gR_ginv`` is T_g R_{g^-1}
(g_dot -> spatial velocity), ``Ad(g) = T_gR_ginv(g) @ T_eL_g(g)`` and
``Ad_inv(g) = Ad(inverse(g))``.
"""

import numpy as np

# Below this |theta| exp/log use Taylor series (error < 1e-20 relative).
_SMALL_ANGLE = 1e-4


def _xyt(g):
    g = np.asarray(g, dtype=float)
    return g[..., 0], g[..., 1], g[..., 2]


def _stack3x3(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    rows = np.broadcast_arrays(m00, m01, m02, m10, m11, m12, m20, m21, m22)
    return np.stack(rows, axis=-1).reshape(rows[0].shape + (3, 3))


def matrix(g):
    """
    Return the homogeneous matrix of poses (x, y, theta).

    :param g: poses ``(..., 3)``
    :return: matrices ``(..., 3, 3)``
    """
    x, y, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return _stack3x3(c, -s, x, s, c, y, 0.0, 0.0, 1.0)


def from_matrix(G):
    """
    Return (x, y, theta) of homogeneous matrices, theta in (-pi, pi].

    :param G: matrices ``(..., 3, 3)``
    :return: poses ``(..., 3)``
    """
    G = np.asarray(G, dtype=float)
    return np.stack([G[..., 0, 2], G[..., 1, 2], np.arctan2(G[..., 1, 0], G[..., 0, 0])], axis=-1)


def compose(a, b):
    """
    Return the group product a b (b expressed in a, placed into a's parent).

    :param a: poses ``(..., 3)``
    :param b: poses ``(..., 3)``
    :return: poses ``(..., 3)``, angles added without wrapping
    """
    ax, ay, at = _xyt(a)
    bx, by, bt = _xyt(b)
    c, s = np.cos(at), np.sin(at)
    return np.stack(np.broadcast_arrays(ax + c * bx - s * by, ay + s * bx + c * by, at + bt),
                    axis=-1)


def inverse(g):
    """
    Return g^-1.

    :param g: poses ``(..., 3)``
    :return: poses ``(..., 3)``
    """
    x, y, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return np.stack([-c * x - s * y, s * x - c * y, -t], axis=-1)


def relative(a, b):
    """
    Return a_b = b^-1 a, the pose of a relative to b (the notes' a_{,b}).

    :param a: poses ``(..., 3)``
    :param b: poses ``(..., 3)``
    :return: poses ``(..., 3)``
    """
    return compose(inverse(b), a)


def hat(xi):
    """
    Return the se(2) matrix of a twist (v_x, v_y, omega).

    :param xi: twists ``(..., 3)``
    :return: matrices ``(..., 3, 3)``
    """
    vx, vy, w = _xyt(xi)
    return _stack3x3(0.0, -w, vx, w, 0.0, vy, 0.0, 0.0, 0.0)


def vee(X):
    """
    Return the twist (v_x, v_y, omega) of an se(2) matrix.

    :param X: matrices ``(..., 3, 3)``
    :return: twists ``(..., 3)``
    """
    X = np.asarray(X, dtype=float)
    return np.stack([X[..., 0, 2], X[..., 1, 2], X[..., 1, 0]], axis=-1)


def _v_coefficients(t):
    """Return (sin t / t, (1 - cos t) / t), accurate near t = 0."""
    t = np.asarray(t, dtype=float)
    small = np.abs(t) < _SMALL_ANGLE
    t_safe = np.where(small, 1.0, t)
    t2 = t * t
    a = np.where(small, 1.0 - t2 / 6.0 + t2 * t2 / 120.0, np.sin(t_safe) / t_safe)
    # 1 - cos t = 2 sin^2(t/2) without the cancellation of the difference.
    b = np.where(small, t / 2.0 - t * t2 / 24.0, 2.0 * np.sin(0.5 * t_safe) ** 2 / t_safe)
    return a, b


def exp(xi):
    """
    Return exp of a twist: the pose reached by following xi for unit time.

    :param xi: twists ``(..., 3)``
    :return: poses ``(..., 3)``
    """
    vx, vy, w = _xyt(xi)
    a, b = _v_coefficients(w)
    return np.stack([a * vx - b * vy, b * vx + a * vy, w], axis=-1)


def log(g):
    """
    Return the twist whose exp is g, with omega in (-pi, pi].

    :param g: poses ``(..., 3)``
    :return: twists ``(..., 3)``
    """
    x, y, t = _xyt(g)
    t = np.arctan2(np.sin(t), np.cos(t))
    t = np.where(t == -np.pi, np.pi, t)
    a, b = _v_coefficients(t)
    det = a * a + b * b
    return np.stack([(a * x + b * y) / det, (-b * x + a * y) / det, t], axis=-1)


def T_eL_g(g):
    """
    Return T_e L_g: body velocity xi -> g_dot = (x_dot, y_dot, theta_dot).

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    _, _, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return _stack3x3(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


def T_gL_ginv(g):
    """
    Return T_g L_{g^-1} = (T_e L_g)^-1: g_dot -> body velocity xi.

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    _, _, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return _stack3x3(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)


def T_eR_g(g):
    """
    Return T_e R_g: spatial velocity xi^s -> g_dot.

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    x, y, _ = _xyt(g)
    return _stack3x3(1.0, 0.0, -y, 0.0, 1.0, x, 0.0, 0.0, 1.0)


def T_gR_ginv(g):
    """
    Return T_g R_{g^-1} = (T_e R_g)^-1: g_dot -> spatial velocity xi^s.

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    x, y, _ = _xyt(g)
    return _stack3x3(1.0, 0.0, y, 0.0, 1.0, -x, 0.0, 0.0, 1.0)


def Ad(g):
    """
    Return Ad_g = (T_g R_{g^-1})(T_e L_g): body velocity -> spatial velocity.

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    x, y, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return _stack3x3(c, -s, y, s, c, -x, 0.0, 0.0, 1.0)


def Ad_inv(g):
    """
    Return Ad_g^-1 = (T_g L_{g^-1})(T_e R_g) = Ad_{g^-1} (the notes' printed matrix).

    :param g: poses ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    x, y, t = _xyt(g)
    c, s = np.cos(t), np.sin(t)
    return _stack3x3(c, s, x * s - y * c, -s, c, x * c + y * s, 0.0, 0.0, 1.0)


def ad(xi):
    """
    Return ad_xi, the matrix of the Lie bracket [xi, .] on twists.

    :param xi: twists ``(..., 3)``
    :return: ``(..., 3, 3)``
    """
    vx, vy, w = _xyt(xi)
    return _stack3x3(0.0, -w, vy, w, 0.0, -vx, 0.0, 0.0, 0.0)


def _pose_and_twist(g, xi):
    """Return x, y, cos theta, sin theta of poses g and v_x, v_y, omega of twists xi."""
    x, y, t = _xyt(g)
    return (x, y, np.cos(t), np.sin(t), *_xyt(xi))


def Ad_inv_apply(g, xi):
    """
    Return Ad_g^-1 xi without forming the matrix (the per-message fast path).

    :param g: poses ``(..., 3)``
    :param xi: twists ``(..., 3)``
    :return: twists ``(..., 3)``
    """
    x, y, c, s, vx, vy, w = _pose_and_twist(g, xi)
    # Velocity of the point (x, y) under xi, rotated into g: R^T (v + w z x p).
    px, py = vx - w * y, vy + w * x
    return np.stack(np.broadcast_arrays(c * px + s * py, -s * px + c * py, w), axis=-1)


def Ad_apply(g, xi):
    """
    Return Ad_g xi without forming the matrix.

    :param g: poses ``(..., 3)``
    :param xi: twists ``(..., 3)``
    :return: twists ``(..., 3)``
    """
    x, y, c, s, vx, vy, w = _pose_and_twist(g, xi)
    return np.stack(np.broadcast_arrays(c * vx - s * vy + w * y, s * vx + c * vy - w * x, w),
                    axis=-1)

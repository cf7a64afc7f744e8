"""
Constraint curvature (height functions) of a local connection, with exact derivatives.

Convention: xi_beta = -A_beta(r) r_dot (rows v_x, v_y, omega; a column A_i per shape
variable) and g_dot = g xi_beta (body velocity).  The constraint curvature of the
loop orientation r_i -> r_j is

    D(-A)_ij = -(dA_j / dr_i - dA_i / dr_j) + [A_i, A_j],

with the se(2) bracket [(x1, y1, t1), (x2, y2, t2)] = (t2 y1 - t1 y2, t1 x2 - t2 x1, 0),
the matrix commutator of the hat maps (``se2.ad``).  By Stokes' theorem a small loop
traced counter-clockwise in (r_i, r_j) moves beta by the integral of D(-A)_ij over
the area it encloses, expressed in beta at the loop (Hatton & Choset, "Nonconservativity
and noncommutativity in locomotion"); the tests check this sign on small circles.

Derivatives are analytic.  Every model here shares Omega(r) = -sum_i K_i [I, S_i]
with K_i = (Ad^-1_{g_i})^T D_i Ad^-1_{g_i} (D_i a constant per-link tensor: drag for
the viscous model) and S_i the link's spatial Jacobian in g_b
(:meth:`~planar_kinematics.core.chain.Chain.spatial_jacobians`).  With sigma_ij = S_i[:, j]
the spatial velocity of link i per unit r_dot_j:

- dK_i / dr_j = -ad(sigma_ij)^T K_i - K_i ad(sigma_ij)   (d Ad_g = ad(sigma) Ad_g);
- dS_i[:, k] / dr_j = ad(sigma_ij) S_i[:, k] when joint j lies nearer the base than
  joint k, else 0 (the product-of-exponentials rule);
- dA / dr_j = Omega_xi^-1 (d Omega_r / dr_j - d Omega_xi / dr_j A);
- the metric M = sum_i (S_i - A)^T K_i (S_i - A) (power for the viscous model, kinetic
  energy for an inertial one) follows by the product rule from the same three.

In a body frame beta = g_b b(r) the curvature is gauge covariant,
D(-A_beta) = Ad^-1_b D(-A), so only b itself is needed, never its derivatives:
the same number as the formula above applied to A_beta (the tests check it against
finite differences of A_beta), and exact for every body frame kind.
"""

from collections import namedtuple

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion.connection import (connection_in_body_frame, Drag,
                                                     drag_matrices)
from planar_kinematics.locomotion.errors import ArgumentError


def link_tensors(config):
    """
    Return the per-link tensors ``(N, 3, 3)`` of the model the config names, in g_i.

    The viscous drag D_i; with the inertial models (floating, perfect_fluid), each
    link's inertia (with its added mass).  A model whose constraints are not link
    tensors (wheeled) has no such tensors: refused in one line.

    :param config: :class:`~planar_kinematics.pipeline.parameters.Config`
    :raises ValueError: for a fixed chain, or a model without link tensors
    """
    chain = config.chain
    if not chain.mobile:
        raise ValueError('chain.base is fixed: a fixed chain has no local connection, so no '
                         'constraint curvature')
    physics = getattr(config, 'physics', None) or config.drag
    if isinstance(physics, Drag):
        return drag_matrices(chain, physics)
    try:
        from planar_kinematics.locomotion import inertial
    except ImportError:   # a release with the viscous model only
        inertial = None
    if inertial is not None and isinstance(physics, inertial.Inertia):
        return inertial.link_inertia_matrices(chain, physics)
    model = getattr(physics, 'model', type(physics).__name__)
    raise ValueError(f'physics.model {model}: its constraints are not link tensors, so the '
                     'curvature and the gait optimiser do not cover it (viscous, floating and '
                     'perfect_fluid do)')


def lie_bracket(a, b):
    """
    Return the se(2) bracket [a, b] = (t2 y1 - t1 y2, t1 x2 - t2 x1, 0) of twists ``(..., 3)``.

    :param a: twists (x1, y1, t1)
    :param b: twists (x2, y2, t2)
    """
    a, b = np.asarray(a), np.asarray(b)
    x1, y1, t1 = a[..., 0], a[..., 1], a[..., 2]
    x2, y2, t2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([t2 * y1 - t1 * y2, t1 * x2 - t2 * x1, np.zeros_like(x1 * x2)], axis=-1)


def _joint_depth(chain):
    """Return each joint's distance from the base link, in joints (1: adjacent)."""
    L, b = chain.joint_link, chain.base_link
    return np.where(L > b, L - b, b - L + 1)


def connection_derivative(chain, D, r, metric=False):
    """
    Return (A, dA) or, with metric, (A, dA, M, dM): the connection in g_b and the metric.

    :param chain: a mobile :class:`~planar_kinematics.core.chain.Chain`
    :param D: per-link tensors ``(N, 3, 3)`` (:func:`link_tensors`)
    :param r: joint values ``(..., n)``
    :return: A ``(..., 3, n)``, dA ``(..., n, 3, n)`` with dA[..., j, :, :] = dA / dr_j;
        M ``(..., n, n)`` and dM ``(..., n, n, n)`` likewise
    """
    r = np.asarray(r, dtype=float)
    g = chain.forward_kinematics(r).g                           # (..., N, 3)
    S = chain.spatial_jacobians(r)                              # (..., N, 3, n)
    Ad_inv_g = se2.Ad_inv(g)                                    # (..., N, 3, 3)
    K = np.swapaxes(Ad_inv_g, -1, -2) @ D @ Ad_inv_g            # (..., N, 3, 3)
    Omega_xi = -K.sum(axis=-3)                                  # (..., 3, 3)
    Omega_r = -(K @ S).sum(axis=-3)                             # (..., 3, n)
    A = np.linalg.solve(Omega_xi, Omega_r)
    ad_sigma = se2.ad(np.swapaxes(S, -1, -2))                   # (..., N, n, 3, 3)
    K_ = K[..., None, :, :]                                     # (..., N, 1, 3, 3)
    dK = -np.swapaxes(ad_sigma, -1, -2) @ K_ - K_ @ ad_sigma    # (..., N, n(j), 3, 3)
    depth = _joint_depth(chain)
    nearer = (depth[:, None] < depth[None, :]).astype(float)    # (n(j), n(k))
    dS = (ad_sigma @ S[..., None, :, :]) * nearer[:, None, :]   # (..., N, n(j), 3, n(k))
    dOmega_xi = -dK.sum(axis=-4)                                # (..., n, 3, 3)
    dOmega_r = -(dK @ S[..., None, :, :] + K_ @ dS).sum(axis=-4)  # (..., n, 3, n)
    rhs = dOmega_r - dOmega_xi @ A[..., None, :, :]
    dA = np.linalg.solve(Omega_xi[..., None, :, :], rhs)
    if not metric:
        return A, dA
    Y = S - A[..., None, :, :]                                  # (..., N, 3, n)
    KY = K @ Y
    M = (np.swapaxes(Y, -1, -2) @ KY).sum(axis=-3)
    dY = dS - dA[..., None, :, :, :]                            # (..., N, n(j), 3, n)
    Y_ = Y[..., None, :, :]
    half = np.swapaxes(dY, -1, -2) @ KY[..., None, :, :]
    dM = (half + np.swapaxes(half, -1, -2)
          + np.swapaxes(Y_, -1, -2) @ dK @ Y_).sum(axis=-4)     # (..., n(j), n, n)
    return A, dA, M, dM


@single_threaded_blas
def constraint_curvature(config, r):
    """
    Return (A_beta, D(-A_beta)): the connection and its constraint curvature in beta.

    D(-A)_ij = -(dA_j / dr_i - dA_i / dr_j) + [A_i, A_j], computed in g_b from the
    analytic derivatives and carried to beta by Ad^-1_b (gauge covariance).

    :param config: :class:`~planar_kinematics.pipeline.parameters.Config`
    :param r: joint values ``(..., n)``
    :return: A_beta ``(..., 3, n)`` and the curvature ``(..., 3, n, n)``,
        ``[..., :, i, j]`` the (x, y, theta) height functions of the orientation r_i -> r_j
    """
    r = np.asarray(r, dtype=float)
    A, dA = connection_derivative(config.chain, link_tensors(config), r)
    dA_ij = np.einsum('...iaj->...aij', dA)                    # dA_j / dr_i (..., 3, i, j)
    columns = np.swapaxes(A, -1, -2)                            # (..., n, 3): A_i
    bracket = lie_bracket(columns[..., :, None, :], columns[..., None, :, :])  # (..., i, j, 3)
    F_b = -(dA_ij - np.swapaxes(dA_ij, -1, -2)) + np.einsum('...ija->...aij', bracket)
    Ad_inv_b = se2.Ad_inv(config.body_frame.beta(r))            # b: beta in g_b
    F = np.einsum('...ab,...bij->...aij', Ad_inv_b, F_b)
    return connection_in_body_frame(config.body_frame, r, A), F


HeightFunctions = namedtuple('HeightFunctions', ['r1', 'r2', 'ccf', 'A', 'frame', 'slice'])
HeightFunctions.__doc__ = (
    'The height functions on a grid of two shape variables: the axes r1, r2 (rad), ccf '
    '(3, len(r1), len(r2)) the x, y, theta curvature of the loop orientation r1 -> r2, A '
    '(3, 2, len(r1), len(r2)) the two columns of A_beta, frame the body frame kind, slice '
    'the values of the other shape variables.')


def height_functions(config, extent, points, slice_values=None, pair=(0, 1)):
    """
    Return the :class:`HeightFunctions` on [-extent, extent]^2 in shape variables ``pair``.

    :param extent: half-width of the grid, rad (m for a prismatic joint), > 0
    :param points: grid nodes per axis, >= 2
    :param slice_values: the other n - 2 shape variables (default zeros)
    :raises ArgumentError: naming slice_values
    """
    n = config.chain.n
    if n < 2:
        raise ValueError(f'the chain has {n} shape variable(s): height functions need two')
    others = [j for j in range(n) if j not in pair]
    values = np.zeros(len(others)) if slice_values is None else np.asarray(
        slice_values, dtype=float)
    if values.shape != (len(others),) or not np.all(np.isfinite(values)):
        raise ArgumentError('slice_values', np.atleast_1d(values).tolist(), f'expected '
                            f'{len(others)} finite values, one per shape variable beyond the '
                            'plotted two')
    axis = np.linspace(-extent, extent, points)
    r = np.zeros((points, points, n))
    r[..., pair[0]], r[..., pair[1]] = np.meshgrid(axis, axis, indexing='ij')
    r[..., others] = values
    A, F = constraint_curvature(config, r)
    i, j = pair
    return HeightFunctions(axis, axis.copy(), np.moveaxis(F[..., :, i, j], -1, 0),
                           np.moveaxis(A[..., :, [i, j]], (-2, -1), (0, 1)),
                           config.body_frame.kind, values)

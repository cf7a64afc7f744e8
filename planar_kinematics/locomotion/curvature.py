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

The derivatives are the model's own (``physics.connection(chain).derivative(r)``, a
:class:`~planar_kinematics.locomotion.pfaffian.Derivative`): analytic for every Pfaffian
model (viscous, floating, perfect_fluid, wheeled:
:func:`~planar_kinematics.locomotion.pfaffian.pfaffian_derivative`), the exact derivative
of the interpolant for a measured table (within a cell for linear, the spline's for
cubic: :mod:`~planar_kinematics.locomotion.table`).  Each model gives A in its own frame c
(g_b, or the frame the table names).  The wheeled model's singular shapes give NaN: the
height functions have a gap there.

In a body frame beta = g_c e(r) the curvature is gauge covariant,
D(-A_beta) = Ad^-1_e D(-A_c), so only e itself is needed, never its derivatives:
the same number as the formula above applied to A_beta (the tests check it against
finite differences of A_beta), and exact for every body frame kind.
"""

from collections import namedtuple

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion.errors import ArgumentError, ModelError


def model_connection(config):
    """
    Return the fast connection of the config's physics model (its ``derivative`` seam).

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
    :raises ModelError: for a fixed chain
    """
    if not config.chain.mobile:
        raise ModelError('chain.base is fixed: a fixed chain has no local connection, so no '
                         'constraint curvature')
    return config.physics.connection or config.physics.model.connection(config.chain)


def frame_in_model_frame(body_frame, model_frame, r):
    """
    Return (e, S_e): beta relative to the model's frame c, and its spatial Jacobian in c.

    e = c^-1 b, S_e = Ad_{c^-1} (S_b - S_c) (d e e^-1 = that times r_dot), with b, c
    beta's and the model's frame in g_b; c = g_b (None): e = b.

    :param model_frame: a :class:`~planar_kinematics.core.body_frame.BodyFrame`, or None
    :param r: joint values ``(..., n)``
    """
    b, S_b = body_frame.spatial_jacobian(r)
    if model_frame is None:
        return b, S_b
    c, S_c = model_frame.spatial_jacobian(r)
    return se2.relative(b, c), se2.Ad_inv(c) @ (S_b - S_c)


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


def curvature_of(A, dA):
    """
    Return D(-A)_ij = -(dA_j / dr_i - dA_i / dr_j) + [A_i, A_j] ``(..., 3, n, n)``.

    :param A: ``(..., 3, n)``
    :param dA: ``(..., n, 3, n)``, dA[..., i, :, j] = dA_j / dr_i
    """
    dA_ij = np.einsum('...iaj->...aij', dA)                    # dA_j / dr_i (..., 3, i, j)
    columns = np.swapaxes(A, -1, -2)                            # (..., n, 3): A_i
    bracket = lie_bracket(columns[..., :, None, :], columns[..., None, :, :])  # (..., i, j, 3)
    return -(dA_ij - np.swapaxes(dA_ij, -1, -2)) + np.einsum('...ija->...aij', bracket)


@single_threaded_blas
def constraint_curvature(config, r):
    """
    Return (A_beta, D(-A_beta)): the connection and its constraint curvature in beta.

    D(-A)_ij = -(dA_j / dr_i - dA_i / dr_j) + [A_i, A_j], computed in the model's frame
    from its own derivatives and carried to beta by Ad^-1 (gauge covariance).  NaN at
    shapes where the model has no connection (wheeled: singular; table: off its grid).

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
    :param r: joint values ``(..., n)``
    :return: A_beta ``(..., 3, n)`` and the curvature ``(..., 3, n, n)``,
        ``[..., :, i, j]`` the (x, y, theta) height functions of the orientation r_i -> r_j
    """
    r = np.asarray(r, dtype=float)
    connection = model_connection(config)
    with np.errstate(invalid='ignore'):
        d = connection.derivative(r)
        e, S_e = frame_in_model_frame(config.body_frame.frame, connection.frame, r)
        Ad_inv_e = se2.Ad_inv(e)
        F = np.einsum('...ab,...bij->...aij', Ad_inv_e, curvature_of(d.A, d.dA))
        return Ad_inv_e @ (d.A - S_e), F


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
        raise ModelError(f'the chain has {n} shape variable(s): height functions need two')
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
                           config.body_frame.frame.kind, values)

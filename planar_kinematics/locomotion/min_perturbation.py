"""
The minimum-perturbation body frame: beta(r) = beta_0(r) E(r) with A_beta as small as possible.

Hatton & Choset's minimum-perturbation coordinates, as GeometricSystemPlotter
computes them, on a grid over the shape region |r_k| <= range (m <= 3 shape
variables), by Q1 finite elements (multilinear on each grid cell, 2-point
Gauss quadrature per axis) and scipy's sparse direct solver.  With the stored
convention xi_beta = -A_beta r_dot and beta = beta_0 E, E = (E_x, E_y, E_theta)
a pose in beta_0 (:func:`~planar_kinematics.core.body_frame.compose_table`),

    A_beta,theta = A_theta - grad E_theta,
    A_beta,xy    = R(-E_theta) (A_x - grad E_x - E_y A_theta, A_y - grad E_y + E_x A_theta),

with A = A_beta_0.  So, in this order (Hatton & Choset's functionals, their
signs written for the stored convention):

1. E_theta minimises int |A_theta - grad E_theta|^2: the Neumann Poisson problem
   lap E_theta = div A_theta, dE_theta/dn = A_theta . n, pinned by E_theta(0) = 0;
2. E_x, E_y minimise int sum_k (A_x,k - d_k E_x - E_y A_theta,k)^2
   + (A_y,k - d_k E_y + E_x A_theta,k)^2 with the unoptimised theta row, which
   is exactly |A_beta,xy|^2 (the rotation by E_theta does not change its norm).

Both are linear least-squares problems over the nodal values; their normal
equations are the Galerkin systems, solved with ``scipy.sparse.linalg.spsolve``
(2-D grids) or its conjugate gradients (3-D grids).
The table (E at the nodes, interpolated multilinearly: the Q1 solution) is handed to
:class:`~planar_kinematics.core.body_frame.BodyFrame` as data and cached to a file
keyed by the chain, the physics model's parameters and grid (:func:`cache_directory`).
Only A enters the functionals, so the frame is built on top of any physics model
(:mod:`~planar_kinematics.locomotion.connection`): ``drag`` below is the model's physics
object (:class:`~planar_kinematics.locomotion.viscous.Drag` for the viscous swimmer).

Cost: the grid has points^m nodes and (points - 1)^m 2^m quadrature points,
at each of which A is evaluated once; the sparse factorisation grows a little
faster than the node count.  3 links (m = 2), 31 x 31: a few hundredths of
a second; 4 links (m = 3), 21^3: about 10 s, 31^3: about 30 s and 1 GB (once: cached).
"""

import hashlib
import itertools
import math
import os
from pathlib import Path
import warnings

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame, ShapeTable, STARTS
from planar_kinematics.locomotion.errors import ModelError
from planar_kinematics.locomotion.table import TABLE
from scipy import sparse
from scipy.sparse.linalg import cg, MatrixRankWarning, spsolve

MAX_SHAPE_VARIABLES = 3
MAX_NODES = 200_000
CACHE_VERSION = 2   # 2: the table holds E only (dE/dr is its interpolant's derivative)
# Direct solves up to this many unknowns (2-D grids); beyond (3-D grids, whose
# sparse factors fill in badly) Jacobi-preconditioned conjugate gradients.
DIRECT_MAX_UNKNOWNS = 20_000
CG_TOLERANCE = 1e-10


def _solve(matrix, rhs):
    """Solve the symmetric positive definite normal equations with a scipy sparse solver."""
    matrix = matrix.tocsc() if matrix.shape[0] <= DIRECT_MAX_UNKNOWNS else matrix.tocsr()
    if matrix.shape[0] <= DIRECT_MAX_UNKNOWNS:
        return spsolve(matrix, rhs)
    x, info = cg(matrix, rhs, rtol=CG_TOLERANCE, maxiter=50 * matrix.shape[0],
                 M=sparse.diags(1.0 / matrix.diagonal()))
    if info != 0:
        raise ModelError(f'min_perturbation: the conjugate-gradient solve did not converge '
                         f'({info} iterations); use fewer body_frame.min_perturbation.points')
    return x


def cache_directory():
    """
    Return the directory of cached tables.

    ``$PLANAR_KINEMATICS_CACHE`` if set, else ``$ROS_HOME/planar_kinematics``, else
    ``~/.ros/planar_kinematics`` (ROS_HOME's default, where ROS 2 keeps its logs).
    """
    if os.environ.get('PLANAR_KINEMATICS_CACHE'):
        return Path(os.environ['PLANAR_KINEMATICS_CACHE'])
    ros_home = os.environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return Path(ros_home) / 'planar_kinematics'


class Grid:
    """A regular grid of ``points`` nodes per axis over [-extent, extent]^m, with Q1 elements."""

    def __init__(self, m, extent, points):
        self.m, self.extent, self.points = m, float(extent), int(points)
        self.spacing = h = 2.0 * self.extent / (self.points - 1)
        self.shape = (self.points,) * m
        self.nodes = self.points ** m
        axis = np.linspace(-self.extent, self.extent, self.points)
        self.axes = [axis] * m
        gauss = 0.5 + np.array([-0.5, 0.5]) / math.sqrt(3.0)
        cells = np.stack(np.meshgrid(*[np.arange(self.points - 1)] * m, indexing='ij'),
                         axis=-1).reshape(-1, m)                        # (cells, m)
        local = np.array(list(itertools.product(gauss, repeat=m)))     # (2^m, m)
        # Quadrature points: every cell times every Gauss point, weight (h / 2)^m.
        t = local[None, :, :]                                          # (1, G, m)
        self.quadrature = (-self.extent + h * (cells[:, None, :] + t)).reshape(-1, m)
        self.weight = (0.5 * h) ** m
        Q = self.quadrature.shape[0]
        rows, cols, values, grads = [], [], [], [[] for _ in range(m)]
        q_index = np.arange(Q).reshape(len(cells), len(local))
        for corner in itertools.product((0, 1), repeat=m):
            c = np.array(corner)
            node = np.ravel_multi_index(tuple((cells + c).T), self.shape)  # (cells,)
            factors = np.where(c, t, 1.0 - t)[0]                       # (G, m)
            rows.append(q_index.ravel())
            cols.append(np.repeat(node, len(local)))
            values.append(np.tile(np.prod(factors, axis=-1), len(cells)))
            for d in range(m):
                others = np.prod(np.delete(factors, d, axis=-1), axis=-1)
                grads[d].append(np.tile((2 * c[d] - 1) / h * others, len(cells)))
        rows, cols = np.concatenate(rows), np.concatenate(cols)

        def matrix(data):
            return sparse.csr_matrix((np.concatenate(data), (rows, cols)), shape=(Q, self.nodes))

        self.N = matrix(values)                        # nodal values -> values at quadrature
        self.G = [matrix(g) for g in grads]            # nodal values -> d/dr_d at quadrature

    def node_coordinates(self):
        """Return every node's shape ``(nodes, m)``, in C order of the grid."""
        return np.stack(np.meshgrid(*self.axes, indexing='ij'), axis=-1).reshape(-1, self.m)

    def integral(self, f):
        """Return the quadrature of values f ``(Q, ...)`` at the quadrature points."""
        return self.weight * np.sum(f, axis=0)


def solve_theta(grid, A_theta):
    """
    Return nodal E_theta minimising int |A_theta - grad E_theta|^2, with E_theta(0) = 0.

    :param A_theta: the theta row at the quadrature points ``(Q, m)``
    """
    L = sum(G.T @ G for G in grid.G).tocsr()
    b = sum(G.T @ A_theta[:, d] for d, G in enumerate(grid.G))
    # Neumann: unique up to a constant; pin one node, then shift so that E(0) = 0.
    pin = grid.nodes // 2
    keep = np.flatnonzero(np.arange(grid.nodes) != pin)
    e = np.zeros(grid.nodes)
    e[keep] = _solve(L[keep][:, keep], b[keep])
    return e - _value_at_origin(grid, e)


def _value_at_origin(grid, e):
    table = ShapeTable(grid.extent, np.repeat(e.reshape(grid.shape)[..., None], 3, axis=-1))
    return table.evaluate(np.zeros(grid.m))[0][0]


def solve_translation(grid, A_x, A_y, A_theta):
    """
    Return nodal (E_x, E_y) minimising int sum_k (A_x,k - d_k E_x - E_y A_theta,k)^2 + (A_y,k - d_k E_y + E_x A_theta,k)^2.

    :param A_x: the x row at the quadrature points ``(Q, m)``; likewise A_y, A_theta
    """  # noqa: E501
    blocks, rhs = [], []
    for d, G in enumerate(grid.G):
        aN = sparse.diags(A_theta[:, d]) @ grid.N
        # Residuals G e_x + A_theta,d N e_y - A_x,d and G e_y - A_theta,d N e_x - A_y,d.
        blocks.append(sparse.hstack([G, aN]))
        blocks.append(sparse.hstack([-aN, G]))
        rhs.extend([A_x[:, d], A_y[:, d]])
    B = sparse.vstack(blocks).tocsr()
    b = np.concatenate(rhs)
    e = _solve(B.T @ B, B.T @ b)
    return e[:grid.nodes], e[grid.nodes:]


def connection_on_grid(chain, drag, start_frame, shapes, chunk=4096):
    """Return A in the start frame at shapes ``(Q, m)``, ``(Q, 3, m)``, in chunks."""
    connection = drag.connection(chain)
    return np.concatenate([connection.in_body_frame(start_frame, shapes[k:k + chunk])
                           for k in range(0, len(shapes), chunk)])


def compute_table(chain, drag, start, extent, points):
    """
    Return the :class:`~planar_kinematics.core.body_frame.ShapeTable` of E(r) over the grid.

    :param start: ``'com_mean'`` or ``'centered'``
    """
    grid = Grid(chain.n, extent, points)
    start_frame = BodyFrame.from_description(chain, start)
    A = connection_on_grid(chain, drag, start_frame, grid.quadrature)   # (Q, 3, m)
    e_theta = solve_theta(grid, A[:, 2, :])
    e_x, e_y = solve_translation(grid, A[:, 0, :], A[:, 1, :], A[:, 2, :])
    values = np.stack([e_x, e_y, e_theta], axis=-1).reshape(grid.shape + (3,))
    return ShapeTable(extent, values)


def cache_key(chain, drag, start, extent, points):
    """Return a hex digest of everything the table depends on."""
    digest = hashlib.sha256()
    # The joints' layout counts only off the seeds' one, so that older tables stay found.
    layout = () if chain.seeds_layout else (chain.joint_origins, chain.prismatic_angles)
    for item in (CACHE_VERSION, chain.link_lengths, chain.link_masses, chain.joint_types,
                 chain.base_link, *drag.cache_items(), start, float(extent), int(points),
                 *layout):
        digest.update(repr(np.asarray(item).tolist()).encode())
    return digest.hexdigest()[:24]


def _cache_path(chain, drag, start, extent, points):
    key = cache_key(chain, drag, start, extent, points)
    return cache_directory() / f'min_perturbation_{key}.npz'


def load_cached(chain, drag, start, extent, points):
    """Return the cached table for a chain and grid, or None when the cache has none."""
    try:
        with np.load(_cache_path(chain, drag, start, extent, points)) as data:
            table = ShapeTable(float(data['extent']), data['values'])
        if table.m == chain.n and table.points == points and _finite(table):
            return table
    except (OSError, ValueError, KeyError):
        pass
    return None


def load_or_compute(chain, drag, start, extent, points, log=None):
    """
    Return the table for a chain and grid, from the cache when it holds it.

    A cache that cannot be read or written is skipped (with a line to ``log``).
    """
    table = load_cached(chain, drag, start, extent, points)
    if table is not None:
        return table
    path = _cache_path(chain, drag, start, extent, points)
    # A non-finite table (overflow, or scipy's singular-matrix NaNs) is refused just below.
    with np.errstate(all='ignore'), warnings.catch_warnings():
        warnings.simplefilter('ignore', MatrixRankWarning)
        table = compute_table(chain, drag, start, extent, points)
    if not _finite(table):
        # Nothing of it could be published (every update would be dropped): refuse the
        # config instead, and cache nothing.
        raise ModelError(f'body_frame.min_perturbation.range = {extent:g}: the '
                         f'minimum-perturbation frame on this grid ({points} points per axis) '
                         'is not finite; choose a smaller range (or check chain.link_lengths '
                         'and physics.*)')
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        temporary = path.with_suffix(f'.{os.getpid()}.tmp.npz')
        np.savez(temporary, extent=extent, values=table.values)
        os.replace(temporary, path)
    except OSError as error:
        if log is not None:
            log(f'min_perturbation: cannot cache the table in {path.parent}: {error}')
    return table


def _finite(table):
    """Return True when every value of a table is finite."""
    return bool(np.all(np.isfinite(table.values)))


def validate(chain, start, extent, points):
    """
    Check a min_perturbation description; raise ModelError naming the parameter.

    :return: (start, extent, points)
    """
    if not chain.mobile:
        raise ModelError('body_frame.type = min_perturbation: needs chain.base mobile')
    if not 1 <= chain.n <= MAX_SHAPE_VARIABLES:
        raise ModelError(f'body_frame.type = min_perturbation: needs 1 to '
                         f'{MAX_SHAPE_VARIABLES} shape variables, this chain has {chain.n}')
    if start not in STARTS:
        raise ModelError(f'body_frame.min_perturbation.from = {start!r}: must be one of '
                         f'{", ".join(STARTS)}')
    if isinstance(extent, bool) or not isinstance(extent, (int, float)) \
            or not math.isfinite(extent) or extent <= 0.0:
        raise ModelError(f'body_frame.min_perturbation.range = {extent!r}: must be a positive '
                         'number (rad; m for a prismatic joint)')
    if isinstance(points, bool) or not isinstance(points, int) or points < 3:
        raise ModelError(f'body_frame.min_perturbation.points = {points!r}: must be an '
                         'integer >= 3')
    if points ** chain.n > MAX_NODES:
        raise ModelError(f'body_frame.min_perturbation.points = {points}: {points}^{chain.n} '
                         f'grid nodes exceed {MAX_NODES}')
    return start, float(extent), points


def min_perturbation_frame(chain, drag, start='com_mean', extent=1.0, points=31,
                           offset=(0.0, 0.0, 0.0), log=None, tables=load_or_compute):
    """
    Return the minimum-perturbation :class:`~planar_kinematics.core.body_frame.BodyFrame`.

    :param start: the frame it starts from, ``'com_mean'`` or ``'centered'``
    :param extent: the grid spans +-extent in every shape variable
    :param points: grid nodes per axis
    :param offset: constant pose composed on the right
    :param tables: where the table comes from, called as :func:`load_or_compute`
        (the node passes one that only reads the cache, and computes elsewhere)
    """
    start, extent, points = validate(chain, start, extent, points)
    if getattr(drag, 'model', None) == 'wheeled':
        # The grid is centred on the straight shape, where the three wheel axles are
        # parallel: A is singular there (and along a curve through it) for any chain.
        raise ModelError('body_frame.type = min_perturbation: physics.model = wheeled is '
                         'singular on the grid (it is centred on the straight shape, whose '
                         'wheel axles are parallel), so the frame is not defined there')
    if getattr(drag, 'model', None) == TABLE and not all(
            axis[0] <= -extent and extent <= axis[-1] for axis in drag.axes):
        grid = ', '.join(f'[{axis[0]:g}, {axis[-1]:g}]' for axis in drag.axes)
        raise ModelError(f'body_frame.min_perturbation.range = {extent:g}: beyond the grid of '
                         f'physics.connection_table ({grid}), where the table has no A')
    table = tables(chain, drag, start, extent, points, log)
    return BodyFrame.from_description(chain, 'min_perturbation', offset=offset, table=table,
                                      start=start)

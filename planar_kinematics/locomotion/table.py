"""
The measured model: the local connection A(r) read from a file, on a regular grid of shapes.

``physics.model: table`` has no Pfaffian: A(r) was measured (or fitted,
``planar_kinematics_fit``) and tabulated, xi_F = -A_F(r) r_dot in the body frame F
the file names.  Two formats (:func:`read_table`):

- ours, ``.npz``: ``r1 .. rn`` (one increasing axis per joint, chain order), ``A``
  ``(3, n, len(r1), .., len(rn))``, ``frame`` (a body frame type, :data:`FRAMES`),
  optional ``samples`` (per grid point; 0 marks a point without an estimate, where A
  may be NaN: shapes in its cells are refused), ``residual`` ``(3, n, ...)`` (the standard
  deviation of each entry of A) and ``metric`` ``(n, n, ...)`` (the power metric:
  power = r_dot^T M r_dot in W, the only energy output of a table);
- GeometricSystemPlotter's ``.mat`` as it ships: ``alpha1``, ``alpha2`` (ndgrid) and
  ``Ax1 Ax2 Ay1 Ay2 Atheta1 Atheta2``, the measured gradient of position with respect
  to shape in sysplotter's baseframe ``center`` (our ``centered``): A = -field, the
  x and y rows times ``physics.table_length_scale``, after the symmetry averaging
  of sysplotter's ``four_way_symmetry`` (:data:`SYMMETRIES`).

Between grid points A is interpolated multilinearly (``linear``: sysplotter's
``interpn``) or by a not-a-knot cubic tensor spline (``cubic``).  A shape off the
grid raises :class:`OutsideGrid`: the node drops the message whole.  A_F is moved
to g_b as every model's A is moved between frames (the notes' eq. 2.63, inverted):
A_b = Ad_F A_F + T_F R_{F^-1} dF/dr.
"""

from bisect import bisect_right
from cmath import rect
from dataclasses import dataclass
import hashlib
import math
from pathlib import Path

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame, CENTERED, COM_MEAN
from planar_kinematics.core.errors import OutsideGrid
from planar_kinematics.core.state import KinematicState
from planar_kinematics.locomotion.errors import ModelError
from planar_kinematics.locomotion.pfaffian import (connection_in_body_frame, Derivative,
                                                   require_mobile)
from scipy.interpolate import make_interp_spline, NdBSpline, RegularGridInterpolator

TABLE = 'table'
FRAMES = (CENTERED, COM_MEAN)      # the frames a table may be expressed in
INTERPOLATIONS = ('linear', 'cubic')
SYMMETRIES = ('none', 'three_link', 'even_odd')
MAT_GRID = ('alpha1', 'alpha2')
MAT_FIELDS = (('Ax1', 'Ax2'), ('Ay1', 'Ay2'), ('Atheta1', 'Atheta2'))
MAT_FRAME = CENTERED               # sysplotter's s.geometry.baseframe = 'center'

# sysplotter's four_way_symmetry (modes None, 3link, EvenOdd): four copies of the field
# (original, reflect_even, reflect_odd, rotate_180), averaged.  A copy is read at the
# image of the shape, (swap the joints?, negate the first?, negate the second?) in that
# order, takes column perm[j] for column j, times a sign per (row x, y, theta; column).
_IDENTITY = ((False, False, False), (0, 1), ((1, 1), (1, 1), (1, 1)))
_TRANSFORMS = {
    'none': (_IDENTITY,) * 4,
    'three_link': (
        _IDENTITY,
        ((True, False, False), (1, 0), ((-1, -1), (1, 1), (-1, -1))),
        ((True, True, True), (1, 0), ((1, 1), (1, 1), (-1, -1))),
        ((False, True, True), (0, 1), ((-1, -1), (1, 1), (1, 1)))),
    'even_odd': (
        _IDENTITY,
        ((False, False, True), (0, 1), ((-1, 1), (1, -1), (-1, 1))),
        ((False, True, False), (0, 1), ((1, -1), (1, -1), (-1, 1))),
        ((False, True, True), (0, 1), ((-1, -1), (1, 1), (1, 1)))),
}


def _refuse(key, path, problem):
    return ModelError(f'{key} = {str(path)!r}: {problem}')


@dataclass(frozen=True, eq=False)
class Table:
    """
    A validated connection table: axes, A in its frame, and what else the file gave.

    ``axes`` a tuple of n increasing arrays, ``A`` ``(3, n, *grid)``, ``frame`` a
    body frame type, ``residual`` ``(3, n, *grid)`` or None, ``metric``
    ``(n, n, *grid)`` or None, ``samples`` ``grid`` or None.
    """

    path: str
    axes: tuple
    A: np.ndarray
    frame: str
    interpolation: str = 'linear'
    symmetry: str = 'none'
    residual: np.ndarray = None
    metric: np.ndarray = None
    samples: np.ndarray = None
    model = TABLE

    @property
    def marked(self):
        """Return whether some grid points have no estimate (A NaN where samples is 0)."""
        return bool(np.isnan(self.A).any())

    @property
    def energy_output(self):
        """Return ``'power'`` when the file gave a metric, else None (no energy output)."""
        return None if self.metric is None else 'power'

    def cache_items(self):
        """Return what a min_perturbation table depends on besides the chain."""
        digest = hashlib.sha256()
        for array in (*self.axes, self.A):
            digest.update(np.ascontiguousarray(array).tobytes())
        return (TABLE, self.frame, self.interpolation, digest.hexdigest()[:16])

    def connection(self, chain):
        """Return the fast :class:`Connection` of this table on ``chain``."""
        return Connection(chain, self)


def physics(chain, model=TABLE, connection_table=None, table_length_scale=1.0,
            table_symmetry='none', table_interpolation='linear', **_):
    """
    Read and validate ``physics.connection_table`` once: the :class:`Table` of ``chain``.

    :raises ModelError: one line naming the parameter (or the file's key) at fault
    """
    if table_interpolation not in INTERPOLATIONS:
        raise ModelError(f'physics.table_interpolation = {table_interpolation!r}: must be '
                         f'one of {", ".join(INTERPOLATIONS)}')
    if table_symmetry not in SYMMETRIES:
        raise ModelError(f'physics.table_symmetry = {table_symmetry!r}: must be one of '
                         f'{", ".join(SYMMETRIES)}')
    scale = table_length_scale
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not (
            math.isfinite(scale) and scale > 0.0):
        raise ModelError(f'physics.table_length_scale = {scale!r}: must be a positive number')
    if not connection_table:
        raise ModelError('physics.connection_table is empty: physics.model table needs the '
                         'path of a .npz or .mat connection table')
    require_mobile(chain)
    table = read_table(connection_table, float(scale), table_symmetry, table_interpolation)
    if table_interpolation == 'cubic' and table.marked:
        raise ModelError('physics.table_interpolation = cubic: physics.connection_table marks '
                         'grid points without an estimate (samples 0, A NaN), which a spline '
                         'would spread over the whole grid; use linear')
    if len(table.axes) != chain.n:
        raise _refuse('physics.connection_table', connection_table,
                      f'the table has {len(table.axes)} joint axes, the chain '
                      f'{chain.n} joints {list(chain.joint_names)}')
    return table


def read_table(path, length_scale=1.0, symmetry='none', interpolation='linear'):
    """
    Return the :class:`Table` in a ``.npz`` (ours) or ``.mat`` (sysplotter's) file.

    :param length_scale: the x and y rows' factor (``.mat`` only: sysplotter's lengthscale)
    :param symmetry: one of :data:`SYMMETRIES`, averaging a two-joint table's field
    :param interpolation: one of :data:`INTERPOLATIONS`
    :raises ModelError: naming physics.connection_table, the file and the problem
    """
    key = 'physics.connection_table'
    suffix = Path(path).suffix.lower()
    if suffix not in ('.npz', '.mat'):
        raise _refuse(key, path, 'must be a .npz (planar_kinematics) or .mat '
                      '(GeometricSystemPlotter) file')
    try:
        if suffix == '.npz':
            with np.load(path, allow_pickle=False) as data:
                contents = {name: data[name] for name in data.files}
        else:
            from scipy.io import loadmat
            contents = loadmat(path)
    except (OSError, ValueError, NotImplementedError) as error:
        raise _refuse(key, path, f'cannot be read ({error})') from None
    if suffix == '.npz':
        axes, A, frame, extra = _npz_contents(path, contents)
    else:
        axes, A, frame, extra = _mat_contents(path, contents, length_scale)
    if symmetry != 'none':
        A = _symmetric(path, axes, A, symmetry)
    return Table(str(path), axes, A, frame, interpolation, symmetry, **extra)


def _axes(path, contents, names):
    axes = []
    for name in names:
        axis = np.asarray(contents[name], dtype=float).ravel()
        if axis.size < 2 or not np.all(np.isfinite(axis)) or not np.all(np.diff(axis) > 0.0):
            raise _refuse('physics.connection_table', path, f'{name} must be an increasing '
                          'axis of at least two finite values')
        axes.append(axis)
    return tuple(axes)


def _grid_array(path, contents, name, leading, grid, unknown=None):
    """
    Return a per-grid-point array of the file, checked: shape, and finite.

    :param unknown: grid points ``grid`` without an estimate (samples 0), where NaN
        (and only NaN) is allowed: the file marks them so
    """
    try:
        value = np.asarray(contents[name], dtype=float)
    except (TypeError, ValueError):
        value = None
    shape = tuple(leading) + tuple(grid)
    if value is None or value.shape != shape:
        got = 'not numbers' if value is None else f'shape {value.shape}'
        raise _refuse('physics.connection_table', path, f'{name} has {got}: expected {shape}')
    finite = np.isfinite(value)
    if unknown is not None:
        finite |= np.isnan(value) & unknown
    if not np.all(finite):
        where = '' if unknown is None else ' where samples > 0 (NaN marks samples 0 only)'
        raise _refuse('physics.connection_table', path, f'{name} is not finite everywhere{where}')
    return value


def _npz_contents(path, contents):
    key = 'physics.connection_table'
    n = 0
    while f'r{n + 1}' in contents:
        n += 1
    for name in ('r1', 'A', 'frame'):
        if name not in contents:
            raise _refuse(key, path, f'has no {name!r} (keys: {", ".join(sorted(contents))})')
    axes = _axes(path, contents, [f'r{k + 1}' for k in range(n)])
    grid = tuple(axis.size for axis in axes)
    extra, unknown = {}, None
    if 'samples' in contents:
        extra['samples'] = _grid_array(path, contents, 'samples', (), grid)
        if np.any(extra['samples'] < 0.0):
            raise _refuse(key, path, 'samples is negative somewhere')
        unknown = extra['samples'] == 0.0
    A = _grid_array(path, contents, 'A', (3, n), grid, unknown)
    if unknown is not None:
        # samples 0 says "no estimate", whatever a writer filled in there (the fit fills
        # the nearest estimate to keep its file finite): the node serves no such cell.
        A[:, :, unknown] = np.nan
    frame = contents['frame']
    frame = str(frame.item()) if frame.dtype.kind == 'U' and frame.size == 1 else None
    if frame not in FRAMES:
        raise _refuse(key, path, f'frame = {frame!r}: must be one of {", ".join(FRAMES)}')
    for name, leading in (('residual', (3, n)), ('metric', (n, n))):
        if name in contents:
            extra[name] = _grid_array(path, contents, name, leading, grid, unknown)
            if unknown is not None:
                extra[name][..., unknown] = np.nan
    if 'residual' in extra and np.any(extra['residual'] < 0.0):
        raise _refuse(key, path, 'residual (a standard deviation) is negative somewhere')
    return axes, A, frame, extra


def _mat_contents(path, contents, length_scale):
    key = 'physics.connection_table'
    for name in MAT_GRID + sum(MAT_FIELDS, ()):
        if name not in contents:
            raise _refuse(key, path, f'has no {name!r}: a GeometricSystemPlotter connection '
                          'needs alpha1, alpha2 and Ax1 Ax2 Ay1 Ay2 Atheta1 Atheta2')
    alpha1 = np.asarray(contents['alpha1'], dtype=float)
    alpha2 = np.asarray(contents['alpha2'], dtype=float)
    if (alpha1.ndim != 2 or alpha1.shape != alpha2.shape
            or np.any(alpha1 != alpha1[:, :1]) or np.any(alpha2 != alpha2[:1, :])):
        raise _refuse(key, path, 'alpha1 and alpha2 must be ndgrid matrices of one shape '
                      '(alpha1 varying down the rows, alpha2 along them)')
    axes = _axes(path, {'alpha1': alpha1[:, 0], 'alpha2': alpha2[0, :]}, MAT_GRID)
    field = np.stack([np.stack([_grid_array(path, contents, name, (), alpha1.shape)
                                for name in row]) for row in MAT_FIELDS])   # (3, 2, N1, N2)
    A = -field
    A[:2] *= length_scale
    return axes, A, MAT_FRAME, {}


def _symmetric(path, axes, A, symmetry):
    """
    Return the mean of the four reflected and rotated copies of a two-joint A on its grid.

    On a grid that the reflections map onto itself, the interpolant of the averaged
    nodes equals the average of the copies interpolated at the reflected shapes, as
    four_way_symmetry computes it (multilinear interpolation commutes with them).
    """
    key = 'physics.table_symmetry'
    if len(axes) != 2:
        raise ModelError(f'{key} = {symmetry}: needs a two-joint table, this one has '
                         f'{len(axes)} joints')
    if not all(np.allclose(axis, -axis[::-1], rtol=0.0, atol=1e-12 * np.abs(axis).max())
               for axis in axes):
        raise ModelError(f'{key} = {symmetry}: the grid of {path!r} is not symmetric about '
                         'r = 0 in each joint')
    if symmetry == 'three_link' and (axes[0].shape != axes[1].shape
                                     or not np.allclose(axes[0], axes[1], rtol=0.0,
                                                        atol=1e-12 * np.abs(axes[0]).max())):
        raise ModelError(f'{key} = three_link: the two joint axes of {path!r} differ (the '
                         'copy with the joints swapped is off the grid)')
    total = np.zeros_like(A)
    for (swap, flip1, flip2), perm, signs in _TRANSFORMS[symmetry]:
        copy = A[:, list(perm)] * np.asarray(signs, dtype=float)[:, :, None, None]
        if swap:
            copy = copy.swapaxes(-1, -2)
        if flip1:
            copy = np.flip(copy, -2)
        if flip2:
            copy = np.flip(copy, -1)
        total += copy
    return total / 4.0


class Connection:
    """
    A table's connection on a chain: A_F interpolated, then moved to g_b.

    The per-message path (:meth:`local_connection_one`) gathers the 2^n corners of
    the shape's cell from a flat copy of the nodes; the batch path uses scipy's
    interpolators.  Both refuse (or, in batches, give NaN at) a shape off the grid.
    """

    def __init__(self, chain, table):
        """Build it for a mobile chain whose n joints are the table's axes."""
        require_mobile(chain)
        self.chain, self.table = chain, table
        self.energy_output = table.energy_output
        self._marked = table.marked
        self.frame = BodyFrame.from_description(chain, kind=table.frame)
        n = chain.n
        self._n = n
        self._zeros = [0.0] * n
        self._sign_columns = chain.kernels.spatial_sign.T.tolist()       # (n, N)
        self._last = (None, None)   # nodes_one's last (shape, values), swapped whole
        self._axes = [axis.tolist() for axis in table.axes]
        self._lows = [axis[0] for axis in self._axes]
        self._highs = [axis[-1] for axis in self._axes]
        grid = tuple(axis.size for axis in table.axes)
        # The nodes as rows (3 n values of A, then the metric's n n, then the residual's
        # 3 n) in C order of the grid.
        blocks = [table.A.reshape(3 * n, -1)]
        if table.metric is not None:
            blocks.append(table.metric.reshape(n * n, -1))
        self._metric = slice(3 * n, 3 * n + n * n)
        self._residual = None
        if table.residual is not None:
            start = 3 * n + (0 if table.metric is None else n * n)
            self._residual = slice(start, start + 3 * n)
            blocks.append(table.residual.reshape(3 * n, -1))
        values = np.ascontiguousarray(np.concatenate(blocks).T)          # (nodes, width)
        self._width = values.shape[1]
        self._flat = values
        strides = [int(np.prod(grid[d + 1:])) for d in range(n)]
        self._strides = strides
        self._corners = [tuple((c >> (n - 1 - d)) & 1 for d in range(n)) for c in range(2 ** n)]
        self._offsets = np.array([sum(b * s for b, s in zip(corner, strides))
                                  for corner in self._corners])
        gridded = values.reshape(grid + (self._width,))
        if table.interpolation == 'cubic':
            self._spline = _cubic_spline(table.axes, gridded)
        else:
            self._spline = None
            self._linear = RegularGridInterpolator(table.axes, gridded, bounds_error=False,
                                                   fill_value=np.nan)

    def contains(self, r):
        """Return whether one shape (n floats) lies on the grid, its boundary included."""
        return all(low <= q <= high for q, low, high in zip(r, self._lows, self._highs))

    def inside(self, r):
        """Return whether each of the shapes ``(..., n)`` lies on the grid ``(...)``."""
        r = np.asarray(r, dtype=float)
        return np.all((r >= self._lows) & (r <= self._highs), axis=-1)

    def describe_grid(self):
        """Return the grid's extent as text: ``[low, high]`` per joint."""
        return ', '.join(f'[{low:g}, {high:g}]' for low, high in zip(self._lows, self._highs))

    def nodes_one(self, r):
        """
        Return the interpolated node values at one shape: A_F's 3 n entries (then M's).

        The last shape's values are kept: a message's A, metric and residual share one
        interpolation.  The array returned is not to be written to.

        :raises OutsideGrid: for a shape off the grid
        """
        shape, last = tuple(r), self._last
        if shape == last[0]:
            return last[1]
        values = self._interpolate(r)
        values.flags.writeable = False
        self._last = (shape, values)
        return values

    def _interpolate(self, r):
        """Return :meth:`nodes_one`'s values, interpolated afresh."""
        if not self.contains(r):
            shape = ', '.join(f'{q:.6g}' for q in r)
            raise OutsideGrid(f'shape r = [{shape}] is outside the grid of '
                              f'physics.connection_table ({self.describe_grid()})')
        if self._spline is not None:
            return self._spline(np.asarray(r, dtype=float)[None, :])[0]
        # The 2^n corner weights, axis by axis, in the order of self._corners.
        base, weights = 0, [1.0]
        for q, axis, stride in zip(r, self._axes, self._strides):
            k = min(max(bisect_right(axis, q) - 1, 0), len(axis) - 2)
            base += k * stride
            f = (q - axis[k]) / (axis[k + 1] - axis[k])
            weights = [x for w in weights for x in (w * (1.0 - f), w * f)]
        values = np.dot(weights, self._flat[self._offsets + base])
        if self._marked and np.isnan(values[:3 * self._n]).any():
            shape = ', '.join(f'{q:.6g}' for q in r)
            raise OutsideGrid(f'shape r = [{shape}] has no estimate in physics.connection_table '
                              '(a grid point of its cell has samples 0)')
        return values

    def nodes(self, r):
        """Return the interpolated node values at shapes ``(..., n)``: NaN off the grid."""
        r = np.asarray(r, dtype=float)
        if self._spline is not None:
            values = self._spline(np.clip(r, self._lows, self._highs))
            return np.where(self.inside(r)[..., None], values, np.nan)
        return self._linear(r)

    def _nodes_and_slopes(self, r):
        """
        Return the interpolant's node values ``(..., width)`` and d / dr_j ``(..., n, width)``.

        Exact derivatives of the interpolant: linear, within the shape's cell (the cell
        :meth:`nodes_one` picks, so one-sided on a face); cubic, the spline's own.
        NaN off the grid.
        """
        inside = self.inside(r)
        n = self._n
        if self._spline is not None:
            clipped = np.clip(r, self._lows, self._highs)
            values = self._spline(clipped)
            slopes = np.stack([self._spline(clipped, nu=tuple(int(d == j) for d in range(n)))
                               for j in range(n)], axis=-2)
        else:
            base, fractions, widths = 0, [], []
            for d, axis in enumerate(self.table.axes):
                k = np.clip(np.searchsorted(axis, r[..., d], side='right') - 1, 0,
                            axis.size - 2)
                widths.append(axis[k + 1] - axis[k])
                fractions.append((r[..., d] - axis[k]) / widths[-1])
                base = base + k * self._strides[d]
            values = 0.0
            slopes = [0.0] * n
            for corner, offset in zip(self._corners, self._offsets):
                node = self._flat[np.where(inside, base, 0) + offset]        # (..., width)
                factors = [f if bit else 1.0 - f for f, bit in zip(fractions, corner)]
                values = values + np.prod(factors, axis=0)[..., None] * node
                for j in range(n):
                    others = factors[:j] + [(1.0 if corner[j] else -1.0) / widths[j]] \
                        + factors[j + 1:]
                    slopes[j] = slopes[j] + np.prod(others, axis=0)[..., None] * node
            slopes = np.stack(slopes, axis=-2)
        return (np.where(inside[..., None], values, np.nan),
                np.where(inside[..., None, None], slopes, np.nan))

    def derivative(self, r, metric=False):
        """
        Return the :class:`~planar_kinematics.locomotion.pfaffian.Derivative` in the table's frame.

        A_F and dA_F / dr of the interpolant (linear or cubic) in the frame F the file
        names (:attr:`frame`), and with metric the file's power metric and its derivative
        (None when the file has none).  NaN off the grid.

        :param r: joint values ``(..., n)``
        """
        r = np.asarray(r, dtype=float)
        n, batch = self._n, r.shape[:-1]
        values, slopes = self._nodes_and_slopes(r)
        A = values[..., :3 * n].reshape(batch + (3, n))
        dA = slopes[..., :3 * n].reshape(batch + (n, 3, n))
        if not metric or self.table.metric is None:
            return Derivative(A, dA, None, None)
        return Derivative(A, dA, values[..., self._metric].reshape(batch + (n, n)),
                          slopes[..., self._metric].reshape(batch + (n, n, n)))

    def _to_base(self, r, A_F):
        """Return A_b = Ad_F A_F + S_F (the inverse of connection_in_body_frame), on arrays."""
        beta, S = self.frame.spatial_jacobian(r)
        return se2.Ad(beta) @ A_F + S

    def _to_base_one(self, state, A_F):
        """
        Return A_b = Ad_F A_F + S_F of one configuration as 3 rows of n floats.

        Plain Python on the state's poses: column j of S_F is F's spatial velocity
        when joint j alone moves at unit rate, which moves link i with sign_ij times
        joint j's screw (-i f_j, 1) about its proximal point f_j (revolute) or (e_j, 0)
        (prismatic); F's own rule (its ``one``) turns the links' velocities into F's.
        """
        chain, start = self.chain, self.frame.start_frame
        e, z = state.e, state.z
        z_F, theta_F = start.one(state)[:2]
        u_F = rect(1.0, theta_F)
        e_bar = [e_i.conjugate() for e_i in e]
        rows, screws = ([], [], []), chain.kernels.screws_one(e, z)
        for j, ((s0, s1, s_w), signs) in enumerate(zip(screws, self._sign_columns)):
            s_v = complex(s0, s1)
            omega = [sign * s_w for sign in signs]
            # Link i's body velocity from its spatial one: v_i = conj(e_i) (V_i + i W_i z_i).
            v = [(sign * s_v + 1j * w * z_i) * e_i
                 for sign, w, z_i, e_i in zip(signs, omega, z, e_bar)]
            unit = KinematicState(chain, state.r, None, (e, z, state.theta, v, omega, None))
            S_v, S_w = start.one(unit)[2:]
            a0, a1, a2 = A_F[j], A_F[self._n + j], A_F[2 * self._n + j]
            V = u_F * complex(a0, a1) - 1j * a2 * z_F + S_v
            rows[0].append(V.real)
            rows[1].append(V.imag)
            rows[2].append(a2 + S_w)
        return [list(row) for row in rows]

    def local_connection(self, r):
        """
        Return A(r) ``(..., 3, n)`` in g_b; NaN at shapes off the grid.

        :param r: joint values ``(..., n)``
        """
        r = np.asarray(r, dtype=float)
        n = self._n
        A_F = self.nodes(r)[..., :3 * n].reshape(r.shape[:-1] + (3, n))
        return self._to_base(r, A_F)

    def local_connection_one(self, r):
        """
        Return A(r) in g_b of one configuration as 3 rows of n floats.

        :param r: n joint values, or the :class:`KinematicState` of one configuration
        :raises OutsideGrid: for a shape off the grid
        """
        state = r if isinstance(r, KinematicState) else self.frame.state(list(r), self._zeros)
        return self._to_base_one(state, self.nodes_one(state.r)[:3 * self._n].tolist())

    def in_body_frame(self, body_frame, r):
        """Return A_beta ``(..., 3, n)`` in a body frame (xi_beta = -A_beta r_dot); NaN off it."""
        return connection_in_body_frame(body_frame, r, self.local_connection(r))

    def metric(self, r):
        """
        Return (A in g_b, the power metric M ``(..., n, n)``) from the table's ``metric``.

        :param r: joint values ``(..., n)``, or one configuration's KinematicState
        :raises ModelError: when the file gave no metric
        :raises OutsideGrid: for one configuration off the grid
        """
        if self.table.metric is None:
            raise ModelError(f'physics.connection_table = {self.table.path!r} has no metric: '
                             'no power (and no kinetic energy) for this table')
        n = self._n
        if isinstance(r, KinematicState):
            values = self.nodes_one(r.r)
            return (np.array(self._to_base_one(r, values[:3 * n].tolist())),
                    values[self._metric].reshape(n, n))
        r = np.asarray(r, dtype=float)
        values = self.nodes(r)
        A_F = values[..., :3 * n].reshape(r.shape[:-1] + (3, n))
        return self._to_base(r, A_F), values[..., self._metric].reshape(r.shape[:-1] + (n, n))

    def input_covariance(self, state, variance, A_b=None):
        """
        Return the covariance of [xi_b; r_dot] ``(3 + n, 3 + n)`` of one configuration.

        xi_b = -A_b r_dot + Ad_F eps with eps_k = -sum_j E_kj r_dot_j, the entries E_kj of
        A_F's error independent with the table's standard deviations ``residual``, and
        r_dot measured with ``variance``: the two inputs are correlated through A_b.

        :param state: the update's :class:`KinematicState` (its r_dot the rates used)
        :param variance: the joint-rate variances ``(n,)``
        :param A_b: the update's A in g_b (3 rows of n), if it has it already
        """
        n = self._n
        values = self.nodes_one(state.r)
        if A_b is None:
            A_b = self._to_base_one(state, values[:3 * n].tolist())
        A_b = np.asarray(A_b, dtype=float)
        sd = values[self._residual].reshape(3, n)
        sigma_F = np.diag((sd * sd) @ np.square(state.r_dot))
        z_F, theta_F = self.frame.start_frame.one(state)[:2]
        Ad = se2.Ad(np.array([z_F.real, z_F.imag, theta_F]))
        sigma_r = np.diag(np.asarray(variance, dtype=float))
        cross = -A_b @ sigma_r                                             # Cov(xi_b, r_dot)
        return np.block([[A_b @ sigma_r @ A_b.T + Ad @ sigma_F @ Ad.T, cross],
                         [cross.T, sigma_r]])


def _cubic_spline(axes, gridded):
    """Return the not-a-knot cubic tensor spline through the nodes ``(*grid, width)``."""
    coefficients, knots = gridded, []
    degrees = tuple(min(3, axis.size - 1) for axis in axes)
    for d, (axis, k) in enumerate(zip(axes, degrees)):
        spline = make_interp_spline(axis, coefficients, k=k, axis=d)
        # BSpline keeps the interpolated axis first in its coefficients.
        coefficients, knots = np.moveaxis(spline.c, 0, d), knots + [spline.t]
    return NdBSpline(tuple(knots), coefficients, degrees)

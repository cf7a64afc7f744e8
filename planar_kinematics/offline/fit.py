"""
A measured local connection: A(r) fitted to recordings of joint states and body motion.

Conventions: the table's A is ``(3, n, K, ..., K)`` on the regular grid of K
points per joint over +-extent; xi = -A(r) r_dot in the body frame named by its
``frame``; rows v_x, v_y, omega, a column per joint in chain order.

The estimator: local weighted least squares (the baseline of the issue, done
with a local quadratic).  About each grid point g, every sample within
:data:`SUPPORT` kernel widths sigma in each joint is weighted by
exp(-|r - g|^2 / (2 sigma^2)), and xi = -sum_j (a_j + b_j . d + d^T C_j d)
r_dot_j with d = (r - g) / sigma is fitted; A(g) is the a_j.  The fit needs
only weighted sums of each bag's samples (:class:`Statistics`), so the bags
of a corpus are reduced one by one, in any process, and summed in bag order:
the local and the cluster runs give the same numbers.

A grid point has an estimate when at least ``min_samples`` samples lie within
half a grid spacing of it in every joint (no estimate is extrapolated beyond
the data) and its weighted normal matrix is well conditioned (the rates excite
every joint there).  Elsewhere ``samples`` is 0 and A and ``residual`` hold
the values of the nearest grid point that has an estimate (a finite fill,
which a reader must not take as measured).

Held out: every :data:`HOLD_OUT_EVERY`-th block of ``block`` seconds of each bag
is left out of a second fit, whose table (interpolated multilinearly)
predicts those samples' xi; the RMS error over the RMS xi of each component is
printed and stored.  The table written is fitted on every sample.
"""

from collections import namedtuple
import math

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame, CENTERED
from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.locomotion.errors import ArgumentError
from planar_kinematics.locomotion.table import FRAMES
from planar_kinematics.offline import streams
from planar_kinematics.offline.bags import BagError, reading
from planar_kinematics.offline.errors import OfflineError
from planar_kinematics.offline.streams import Samples

SUPPORT = 2.5          # kernel widths either side of a grid point
HOLD_OUT_EVERY = 5     # every 5th block is held out
CONDITION_LIMIT = 1e8  # of a grid point's scaled normal matrix
MEMORY_LIMIT = 2e9     # bytes of the sums of one bag's training and held-out samples
COMPONENTS = ('v_x', 'v_y', 'omega')
# A grid point's table entries: the fit writes them all, the node reads A (and the rest).
TABLE_KEYS = ('A', 'frame', 'samples', 'residual')

Options = namedtuple('Options', [
    'pose_topic', 'twist_topic', 'pose_frame', 'tf_child', 'joint_topic', 'rates', 'window',
    'extent', 'points', 'bandwidth', 'min_samples', 'block', 'frame', 'degree'],
    defaults=(None, None, streams.BETA, None, '/joint_states', 'smoothed', 0.2, 1.0, 11, 0.8,
              8, 2.0, None, 2))
Options.__doc__ = (
    'What a fit reads and how: ``pose_topic`` (world poses) or ``twist_topic`` (body twists) '
    'of the chain frame ``pose_frame`` (TF: the child frame ``tf_child``); ``rates`` one of '
    'streams.RATES; ``window`` the half-width (s) of the local polynomial; the grid: '
    '``points`` per joint over +-``extent``; ``bandwidth`` the kernel width in grid spacings; '
    '``min_samples`` near a grid point for an estimate; ``block`` (s) of the hold-out split; '
    "``frame`` the body frame type of the table (None: the params file's, or centered).")

Table = namedtuple('Table', ['axes', 'A', 'frame', 'samples', 'residual', 'estimated'])
Table.__doc__ = ('A fitted connection: ``axes`` n increasing (K,) arrays, ``A`` (3, n, K, ..., '
                 'K), ``frame`` its body frame type, ``samples`` (K, ..., K) the samples each '
                 'estimate used (0: none), ``residual`` (3, n, K, ..., K) the standard '
                 'deviation of each entry of A, ``estimated`` (K, ..., K) bool.')

Heldout = namedtuple('Heldout', ['samples', 'rms_error', 'rms_xi', 'outside'])
Heldout.__doc__ = ('The table of the training blocks on the held-out samples: how many it '
                   'predicted, the RMS error and RMS xi per component (3,), and how many fell '
                   'where it has no estimate.')


class FitError(OfflineError, ValueError):
    """A fit that cannot be made (no data, no overlap, bad options): one line for the user."""


def table_frame(config, frame=None):
    """
    Return the body frame type of the table and its BodyFrame on the chain.

    The params file's body frame when a table may be expressed in it
    (:data:`~planar_kinematics.locomotion.table.FRAMES`, without offset), else centered.
    """
    own = config.body_frame.frame
    if frame is None:
        frame = own.kind if own.kind in FRAMES and not own.has_offset else CENTERED
    if frame not in FRAMES:
        raise ArgumentError('frame', frame, f'the table frame must be one of {", ".join(FRAMES)}')
    if frame == own.kind and not own.has_offset:
        return frame, own
    return frame, BodyFrame.from_description(config.chain, frame)


# -- one bag's samples ---------------------------------------------------------

def bag_samples(path, config, options):
    """
    Return the aligned :class:`~planar_kinematics.offline.streams.Samples` of one bag.

    Joint states at their stamps; the pose (or twist) stream fitted there
    (:func:`~planar_kinematics.offline.streams.local_polynomial`), its body
    velocity carried to the table's frame through the chain.

    :raises BagError: for missing topics, one without a finite sample, or a bag whose
        streams do not overlap
    """
    _, target = table_frame(config, options.frame)
    pose_frame = streams.frame_of(config, options.pose_frame)
    window = options.window
    with reading(path) as reader:
        positions, velocities, messages = streams.read_joint_states(
            reader, config, options.joint_topic)
        if options.twist_topic is not None:
            body = streams.read_twists(reader, options.twist_topic)
        else:
            body = streams.read_poses(reader, options.pose_topic, options.tf_child)
    # The streams keep finite samples only: a topic of NaN values is left empty.
    for stream, topic in ((positions, options.joint_topic),
                          (body, options.twist_topic or options.pose_topic)):
        if not len(stream.t):
            raise BagError(f'{path}: no message on {topic} has finite values')
    positions = streams.cleaned(positions, window)
    body = streams.cleaned(body, window)
    at = positions.t
    r, r_dot, ok = streams.local_polynomial(positions, at, window)
    if options.rates == 'recorded':
        if velocities is None:
            raise BagError(f'{path}: the joint states carry no full velocity array for rates '
                           '= recorded')
        r_dot = _at(velocities, at)
    elif options.rates == 'node':
        r_dot = streams.node_rates(config, messages, at)
    value, derivative, ok_body = streams.local_polynomial(body, at, window)
    ok &= ok_body & np.all(np.isfinite(r_dot), axis=1)
    if not ok.any():
        raise BagError(f'{path}: the joint states ({_span(positions.t)}) and the '
                       f'{"twists" if options.twist_topic else "poses"} ({_span(body.t)}) '
                       'do not overlap: no joint state has the body motion around it')
    if options.twist_topic is not None:
        xi_p = value[ok]
    else:
        xi_p = streams.body_twist_of_poses(value[ok], derivative[ok])
    r, r_dot = r[ok], r_dot[ok]
    xi = streams.carried(config, r, r_dot, xi_p, pose_frame, target)
    return Samples(at[ok], r, r_dot, xi)


def _at(stream, at):
    """Return the stream's values at times ``at`` (exact stamps; nan where absent)."""
    k = np.clip(np.searchsorted(stream.t, at), 0, max(len(stream.t) - 1, 0))
    hit = (len(stream.t) > 0) & (stream.t[k] == at)
    return np.where(hit[:, None], stream.values[k], np.nan)


def _span(t):
    return f'{t[0]:.3f} to {t[-1]:.3f} s' if len(t) else 'none'


# -- sufficient statistics on the grid ------------------------------------------

Grid = namedtuple('Grid', ['axes', 'spacing', 'sigma'])


def grid_of(n, extent, points, bandwidth):
    """Return the :class:`Grid` of ``points`` per joint over +-``extent``."""
    if not (math.isfinite(extent) and extent > 0.0):
        raise ArgumentError('extent', float(extent), 'must be a positive number (rad, m for '
                            'prismatic): the grid spans +-{name} in every joint')
    if points < 3:
        raise ArgumentError('points', points, 'at least 3 grid points per joint')
    if not (math.isfinite(bandwidth) and bandwidth > 0.0):
        raise ArgumentError('bandwidth', float(bandwidth), 'must be positive (grid spacings)')
    axis = np.linspace(-extent, extent, points)
    spacing = axis[1] - axis[0]
    return Grid((axis,) * n, spacing, bandwidth * spacing)


def check_size(n, points, degree, limit=MEMORY_LIMIT):
    """
    Refuse a grid whose sums would not fit in memory (four matrices p x p per grid point).

    :raises ArgumentError: naming the points per joint, with what the sums would take
    """
    if degree not in (1, 2):
        raise ArgumentError('degree', degree, 'the local polynomial is 1 (affine) or 2 '
                            '(quadratic)')
    p = n * basis_size(n, degree)
    need = 4 * points ** n * p * p * 8
    if need > limit:
        raise ArgumentError('points', points, f'a {points}^{n} grid needs {need / 1e9:.1f} GB '
                            f'for its sums with the degree {degree} local polynomial (the limit '
                            f'is {limit / 1e9:g} GB): fewer points per joint, or degree 1')


def basis_size(n, degree):
    """Return how many terms the local polynomial of ``degree`` (1 or 2) in n joints has."""
    return 1 + n + (n * (n + 1) // 2 if degree == 2 else 0)


def _basis(d, degree):
    """Return the local basis [1, d_k, (degree 2:) d_k d_l (k <= l)] of offsets d (M, n)."""
    n = d.shape[1]
    terms = [np.ones(len(d))] + [d[:, k] for k in range(n)]
    if degree == 2:
        terms += [d[:, k] * d[:, m] for k in range(n) for m in range(k, n)]
    return np.column_stack(terms)


Statistics = namedtuple('Statistics', ['XX', 'XY', 'YY', 'XX2', 'weight', 'count', 'near'])
Statistics.__doc__ = ('Weighted sums of one set of samples at every grid point G: XX (G, p, '
                      'p) = sum w x x^T, XY (G, p, 3), YY (G, 3), XX2 (G, p, p) = sum w^2 x '
                      "x^T (for the estimate's variance), weight (G,), count (G,) samples in "
                      'the support, near (G,) samples within half a spacing.')


def add(a, b):
    """Return the sum of two :class:`Statistics` (field by field)."""
    return Statistics(*(x + y for x, y in zip(a, b)))


def statistics(samples, grid, degree=2, progress=None):
    """
    Return the :class:`Statistics` of ``samples`` on ``grid``.

    :param progress: a callable taking how many grid points were done, or None
    """
    axes, n = grid.axes, len(grid.axes)
    shape = tuple(len(a) for a in axes)
    G = int(np.prod(shape))
    p = n * basis_size(n, degree)
    XX, XY, XX2 = np.zeros((G, p, p)), np.zeros((G, p, 3)), np.zeros((G, p, p))
    YY, weight = np.zeros((G, 3)), np.zeros(G)
    count, near = np.zeros(G, np.int64), np.zeros(G, np.int64)
    r, r_dot, xi = samples.r, samples.r_dot, samples.xi
    # Per joint and grid index: which samples lie within the support (M,) each.
    within = [[np.abs(r[:, k] - a) <= SUPPORT * grid.sigma for a in axes[k]] for k in range(n)]
    for flat, index in enumerate(np.ndindex(*shape)):
        mask = within[0][index[0]]
        for k in range(1, n):
            mask = mask & within[k][index[k]]
        if progress is not None and flat % 64 == 63:
            progress(64)
        if not mask.any():
            continue
        g = np.array([axes[k][index[k]] for k in range(n)])
        d = (r[mask] - g) / grid.sigma
        w = np.exp(-0.5 * np.sum(d * d, axis=1))
        X = -(r_dot[mask][:, :, None] * _basis(d, degree)[:, None, :]).reshape(len(d), p)
        Y = xi[mask]
        Xw = X * w[:, None]
        XX[flat], XY[flat], XX2[flat] = Xw.T @ X, Xw.T @ Y, Xw.T @ Xw
        YY[flat], weight[flat] = w @ (Y * Y), w.sum()
        count[flat] = len(d)
        near[flat] = np.count_nonzero(np.all(np.abs(d) <= 0.5 * grid.spacing / grid.sigma,
                                             axis=1))
    if progress is not None:
        progress(G % 64)
    return Statistics(XX, XY, YY, XX2, weight, count, near)


def held_out_mask(t, block):
    """Return which samples of one bag fall in its held-out blocks."""
    if len(t) == 0:
        return np.zeros(0, bool)
    return (np.floor((t - t[0]) / block).astype(np.int64) % HOLD_OUT_EVERY) == \
        HOLD_OUT_EVERY - 1


BagResult = namedtuple('BagResult', ['source', 'train', 'held', 'held_samples', 'count', 'error'])
BagResult.__doc__ = ('One bag reduced: its Statistics of the training and of the held-out '
                     'blocks, the held-out Samples, how many aligned samples, or an error line.')


def reduce_bag(params, source, options, progress=False):
    """
    Return the :class:`BagResult` of one bag: the task a process or a Dask worker runs.

    :param params: the params file's path (the worker reads it, as the bag tool's do)
    """
    from planar_kinematics.pipeline.config.parameters import config_from_file
    try:
        config = config_from_file(params, warn=lambda text: None)
        samples = bag_samples(source, config, options)
        grid = grid_of(config.chain.n, options.extent, options.points, options.bandwidth)
        held = held_out_mask(samples.t, options.block)
        train = Samples(*(x[~held] for x in samples))
        test = Samples(*(x[held] for x in samples))
        bar = _bar(source, grid, progress)
        try:
            tick = None if bar is None else bar.update
            stats = (statistics(train, grid, options.degree, tick),
                     statistics(test, grid, options.degree, tick))
        finally:
            if bar is not None:
                bar.close()
        return BagResult(str(source), stats[0], stats[1], test, len(samples.t), None)
    except (PlanarKinematicsError, OSError) as error:   # a BagError, the params file's ...
        text = str(error)
        return BagResult(str(source), None, None, None, 0,
                         text if text.startswith(str(source)) else f'{source}: {text}')


def _bar(source, grid, progress):
    if not progress:
        return None
    from tqdm import tqdm
    total = 2 * int(np.prod([len(a) for a in grid.axes]))
    return tqdm(total=total, desc=str(source)[-40:], unit='point', leave=False)


# -- the table -------------------------------------------------------------------

def solve(stats, grid, n, min_samples):
    """
    Return (A (3, n, G), residual (3, n, G), estimated (G,)) of summed :class:`Statistics`.

    Every grid point's normal equations N = X^T W X are scaled to unit diagonal
    before the condition check and the solve.  ``residual`` is the standard
    deviation of each entry of A: the weighted least squares' sandwich
    s_k^2 N^-1 (X^T W^2 X) N^-1 with s_k^2 the weighted mean squared residual of
    component k.
    """
    G, p = stats.XX.shape[:2]
    q = p // n
    diagonal = np.einsum('gii->gi', stats.XX)
    scale = np.where(diagonal > 0.0, 1.0 / np.sqrt(np.where(diagonal > 0.0, diagonal, 1.0)),
                     0.0)
    N = stats.XX * scale[:, :, None] * scale[:, None, :]
    estimated = (stats.near >= min_samples) & np.all(diagonal > 0.0, axis=1)
    condition = np.full(G, np.inf)
    if estimated.any():
        condition[estimated] = np.linalg.cond(N[estimated])
    estimated &= condition < CONDITION_LIMIT
    N[~estimated] = np.eye(p)
    inverse = np.linalg.inv(N) * scale[:, :, None] * scale[:, None, :]   # N^-1 (G, p, p)
    c = inverse @ stats.XY                                           # (G, p, 3)
    # Weighted residual sum of squares per component: Y'WY - 2 c'X'WY + c'X'WX c.
    rss = stats.YY - 2.0 * np.einsum('gpk,gpk->gk', c, stats.XY) + \
        np.einsum('gpk,gpq,gqk->gk', c, stats.XX, c)
    variance = np.maximum(rss, 0.0) / np.where(stats.weight > 0.0, stats.weight, 1.0)[:, None]
    sandwich = np.einsum('gii->gi', inverse @ stats.XX2 @ inverse)[:, 0::q]   # (G, n)
    residual = np.sqrt(variance[:, :, None] * np.maximum(sandwich, 0.0)[:, None, :])
    A = np.transpose(c[:, 0::q, :], (2, 1, 0))                     # (3, n, G)
    return A, np.transpose(residual, (1, 2, 0)), estimated


def table_of(stats, grid, frame, min_samples):
    """Return the :class:`Table` of summed Statistics, unestimated points filled."""
    from scipy.ndimage import distance_transform_edt
    n = len(grid.axes)
    shape = tuple(len(a) for a in grid.axes)
    A, residual, estimated = solve(stats, grid, n, min_samples)
    A = A.reshape((3, n) + shape)
    residual = residual.reshape((3, n) + shape)
    estimated = estimated.reshape(shape)
    samples = np.where(estimated, stats.count.reshape(shape), 0)
    if not estimated.any():
        size = 'x'.join(map(str, shape))
        raise FitError(f'no grid point has enough data: no point of the {size}'
                       f' grid over +-{grid.axes[0][-1]:g} has {min_samples} samples within half'
                       ' a spacing with rates that excite every joint (widen the range, use '
                       'fewer points, or record longer)')
    if not estimated.all():
        # The nearest estimated point's values: finite, and marked by samples = 0.
        nearest = distance_transform_edt(~estimated, return_distances=False,
                                         return_indices=True)
        A = A[(slice(None), slice(None)) + tuple(nearest)]
        residual = residual[(slice(None), slice(None)) + tuple(nearest)]
    return Table(grid.axes, A, frame, samples.astype(np.int64), residual, estimated)


def interpolate(table, r):
    """Return the multilinear interpolant of the table's A at shapes r (M, n): (M, 3, n)."""
    from scipy.interpolate import RegularGridInterpolator
    n = len(table.axes)
    values = np.moveaxis(table.A.reshape((3 * n,) + table.A.shape[2:]), 0, -1)
    interpolant = RegularGridInterpolator(table.axes, values, method='linear',
                                          bounds_error=False, fill_value=np.nan)
    return interpolant(r).reshape(len(r), 3, n)


def held_out(table, samples):
    """Return the :class:`Heldout` figures of ``table`` on ``samples``."""
    r, r_dot, xi = samples.r, samples.r_dot, samples.xi
    n = len(table.axes)
    inside = np.all(np.abs(r) <= table.axes[0][-1], axis=1) if len(r) else np.zeros(0, bool)
    if inside.any():
        # Only where the nearest grid point has an estimate.
        nearest = np.rint((r[inside] - table.axes[0][0]) /
                          (table.axes[0][1] - table.axes[0][0])).astype(int)
        ok = table.estimated[tuple(nearest[:, k] for k in range(n))]
        inside[np.flatnonzero(inside)[~ok]] = False
    if not inside.any():
        return Heldout(0, np.full(3, np.nan), np.full(3, np.nan), len(r))
    A = interpolate(table, r[inside])
    error = -np.einsum('mij,mj->mi', A, r_dot[inside]) - xi[inside]
    return Heldout(int(inside.sum()), np.sqrt(np.mean(error ** 2, axis=0)),
                   np.sqrt(np.mean(xi[inside] ** 2, axis=0)), int(len(r) - inside.sum()))


Fit = namedtuple('Fit', ['table', 'heldout', 'samples', 'bags'])
Fit.__doc__ = ('A finished fit: the Table (every sample), the Heldout figures of the '
               'table of the training blocks, how many aligned samples, and how many bags.')


def combine(results, config, options):
    """
    Return the :class:`Fit` of the :class:`BagResult` of every bag, summed in the given order.

    :raises FitError: when no bag gave samples
    """
    good = [result for result in results if result.error is None]
    if not good:
        raise FitError('no bag gave samples to fit')
    frame, _ = table_frame(config, options.frame)
    grid = grid_of(config.chain.n, options.extent, options.points, options.bandwidth)
    train = good[0].train
    held = good[0].held
    for result in good[1:]:
        train, held = add(train, result.train), add(held, result.held)
    table = table_of(add(train, held), grid, frame, options.min_samples)
    training = table_of(train, grid, frame, options.min_samples)
    test = Samples(*(np.concatenate([getattr(r.held_samples, f) for r in good])
                     for f in Samples._fields))
    return Fit(table, held_out(training, test), sum(r.count for r in good), len(good))


def save(path, fit, config, options):
    """
    Write the fit as the table format ``.npz`` (``physics.connection_table``).

    Keys: ``r1`` .. ``rn``, ``A``, ``frame``, ``samples``, ``residual``, and what
    the fit adds: ``joint_names``, ``estimated``, ``heldout_rms_error``,
    ``heldout_rms_xi``, ``heldout_samples``, ``estimator``.
    """
    table, heldout = fit.table, fit.heldout
    arrays = {f'r{k + 1}': axis for k, axis in enumerate(table.axes)}
    arrays.update(A=table.A, frame=np.array(table.frame), samples=table.samples,
                  residual=table.residual, estimated=table.estimated,
                  joint_names=np.array(config.chain.joint_names),
                  heldout_rms_error=heldout.rms_error, heldout_rms_xi=heldout.rms_xi,
                  heldout_samples=np.array(heldout.samples),
                  estimator=np.array(describe_estimator(options)))
    with open(path, 'wb') as stream:
        np.savez(stream, **arrays)


def describe_estimator(options):
    """Return one line naming the estimator and its settings."""
    return (f'local weighted quadratic least squares, Gaussian kernel of {options.bandwidth:g} '
            f'grid spacings, rates {options.rates}, local polynomial window +-{options.window:g}'
            f' s, hold-out every {HOLD_OUT_EVERY}th block of {options.block:g} s')

"""
The figure of the height functions: x, y and theta constraint curvature over two shape variables.

Each panel is one row of D(-A_beta)
(:func:`~planar_kinematics.locomotion.curvature.height_functions`) as a colour map
(red: a loop traced counter-clockwise in (r1, r2) moves beta in +x, +y or +theta;
blue: the opposite), with that row of -A_beta as arrows (the direction of shape
motion that moves beta the most in that direction, to first order) and, given
one, a gait's loop drawn on top.  Shapes where the model has no connection (the
wheeled model's singular set, a table's cells without an estimate) are NaN in the
height functions and blank in the figure; near them the values grow without bound,
so the colour scale and the arrows are capped at a percentile of the finite values
(:data:`CAP_PERCENTILE`).  Matplotlib's object-oriented API on the Agg canvas: no
display, no pyplot state.
"""

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
import numpy as np

ROWS = (('x', 'x [m / rad\u00b2]'), ('y', 'y [m / rad\u00b2]'),
        ('\u03b8', '\u03b8 [rad / rad\u00b2]'))
ARROWS = 15   # arrows per axis
CAP_PERCENTILE = 98.0   # with blank shapes: the colour limit and the longest arrow


def _limit(values, capped):
    """Return the colour limit: the largest |value|, or with ``capped`` a high percentile."""
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0:
        return 1.0
    return float(np.percentile(finite, CAP_PERCENTILE) if capped else finite.max()) or 1.0


def _arrows(U, V, capped):
    """Return the arrows (U, V) masked where not finite, capped in length with ``capped``."""
    length = np.hypot(U, V)
    if capped and np.isfinite(length).any():
        cap = np.percentile(length[np.isfinite(length)], CAP_PERCENTILE)
        shrink = np.divide(cap, length, out=np.ones_like(length), where=length > cap)
        U, V = U * shrink, V * shrink
    return np.ma.masked_invalid(U), np.ma.masked_invalid(V)


def plot_height_functions(path, heights, names, gait=None, title=None):
    """
    Write a PNG of the three height functions, their -A_beta rows and a gait's loop.

    :param heights: :class:`~planar_kinematics.locomotion.curvature.HeightFunctions`
    :param names: the two plotted shape variables' names (axis labels)
    :param gait: anything with ``period`` and ``joints(t)`` (a FourierGait), or None
    :param title: figure title
    """
    figure = Figure(figsize=(15.0, 5.0), layout='constrained')
    FigureCanvasAgg(figure)
    r1, r2 = heights.r1, heights.r2
    every = max(1, len(r1) // ARROWS)
    X, Y = np.meshgrid(r1[::every], r2[::every], indexing='ij')
    loop = None
    if gait is not None:
        r, _ = gait.joints(np.linspace(0.0, gait.period, 401))
        loop = r[:, :2]
    # Blank shapes: nearest shading, so that a NaN node leaves its cell empty.
    blank = not (np.all(np.isfinite(heights.ccf)) and np.all(np.isfinite(heights.A)))
    for a, ax in enumerate(figure.subplots(1, 3)):
        values = heights.ccf[a]
        limit = _limit(values, blank)
        mesh = ax.pcolormesh(r1, r2, np.ma.masked_invalid(values.T), cmap='RdBu_r',
                             vmin=-limit, vmax=limit, shading='nearest' if blank else 'gouraud')
        figure.colorbar(mesh, ax=ax, shrink=0.85, label=ROWS[a][1],
                        extend='both' if blank else 'neither')
        U, V = _arrows(-heights.A[a, 0][::every, ::every], -heights.A[a, 1][::every, ::every],
                       blank)
        ax.quiver(X, Y, U, V, color='0.15', alpha=0.6, angles='xy', pivot='mid')
        if loop is not None:
            ax.plot(loop[:, 0], loop[:, 1], color='black', linewidth=2.2)
            middle = len(loop) // 8
            ax.annotate('', xy=loop[middle + 1], xytext=loop[middle - 1],
                        arrowprops={'arrowstyle': '-|>', 'color': 'black', 'linewidth': 2,
                                    'mutation_scale': 18})
            ax.plot(*loop[0], 'o', color='black', markersize=5)
        ax.set_title(f'{ROWS[a][0]} height function')
        ax.set_xlabel(f'{names[0]} [rad]')
        ax.set_ylabel(f'{names[1]} [rad]')
        ax.set_xlim(r1[0], r1[-1])
        ax.set_ylim(r2[0], r2[-1])
        ax.set_aspect('equal')
    if title:
        figure.suptitle(title)
    figure.savefig(path, dpi=100)

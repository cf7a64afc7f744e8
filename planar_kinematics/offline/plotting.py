"""
The figure of a run shared by the demo and planar_kinematics_plot (matplotlib, no display).

Top: snapshots of the chain's configuration over a cycle, from the core's
forward kinematics, drawn in the body frame beta (mobile chain) or the fixed
frame (fixed chain).  Below: v_x, v_y and omega of each link's body velocity
(medial frames when published) and of beta, against time.  Uses matplotlib's
object-oriented API with the Agg canvas, so no display and no pyplot state.
"""

from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import POINTS
from planar_kinematics.offline.bags import output_topics
from planar_kinematics.offline.errors import InputError

COMPONENTS = (('v_x', 'v_x [m/s]'), ('v_y', 'v_y [m/s]'), ('omega', '\u03c9 [rad/s]'))


def plotted_topics(config):
    """
    Return the twists a plot shows: one frame per link, then beta.

    The medial frames when they are published, else the first published point.

    :return: list of :class:`~planar_kinematics.offline.bags.OutputTopic`
    """
    topics = output_topics(config)
    points = [t.point for t in topics if t.point is not None]
    medial = POINTS.index('medial')
    point = medial if medial in points else (points[0] if points else None)
    return [t for t in topics if t.point is None or t.point == point]


def link_colors(count):
    """Return ``count`` distinct colours, tail to head (tab10, or viridis beyond ten)."""
    if count <= 10:
        return [f'C{i}' for i in range(count)]
    return [colormaps['viridis'](x) for x in np.linspace(0.0, 0.9, count)]


def snapshot_indices(t, count, period=None):
    """
    Return the indices of ``count`` samples of ``t`` spread over one period.

    :param t: sample times ``(M,)``, increasing
    :param period: the span to cover from ``t[0]`` (k / count of a period, k < count);
        None: all of ``t``, ends included
    """
    if len(t) == 0:
        return np.zeros(0, dtype=int)
    if period is None or period <= 0.0:
        wanted = np.linspace(t[0], t[-1], count)
    else:
        # Over a period the last snapshot would repeat the first: leave it out.
        wanted = t[0] + period * np.arange(count) / count
    return np.unique(np.clip(np.searchsorted(t, wanted), 0, len(t) - 1))


def chain_frames_for_plot(config, r):
    """
    Return link frames (f, h) to draw and the poses of the reference frame.

    :param r: joint values ``(k, n)``
    :return: (f ``(k, N, 3)``, h ``(k, N, 3)``, reference poses ``(k, 3)``): relative
        to beta for a mobile chain (so the reference is beta at the origin), in
        the fixed frame for a fixed chain (the reference is chain.base_pose)
    """
    chain = config.chain
    frames = chain.forward_kinematics(r)
    if not chain.mobile:
        base = np.broadcast_to(chain.base_pose, (len(r), 3))
        return frames.f, frames.h, base
    beta = config.body_frame.frame.beta(r)[:, None, :]
    return (se2.relative(frames.f, beta), se2.relative(frames.h, beta),
            np.zeros((len(r), 3)))


class _Snapshots:
    """The snapshots' frames and their placement side by side, in data units."""

    def __init__(self, config, t, r, indices, t0):
        self.config = config
        self.times = t[indices] - t0
        self.f, self.h, self.ref = chain_frames_for_plot(config, r[indices])
        xs = np.concatenate([self.f[..., 0].ravel(), self.h[..., 0].ravel(), self.ref[:, 0]])
        ys = np.concatenate([self.f[..., 1].ravel(), self.h[..., 1].ravel(), self.ref[:, 1]])
        width, height = xs.max() - xs.min(), ys.max() - ys.min()
        scale = float(np.mean(config.chain.link_lengths))
        self.spacing = width + max(0.6 * scale, 0.15 * width)
        self.arrow = max(0.3 * scale, 0.08 * width)
        margin = 0.05 * max(width, height) + 0.1 * scale
        self.scale_bar = scale_bar_length(scale)
        self.x_range = (xs.min() - margin,
                        xs.max() + (len(indices) - 1) * self.spacing + margin)
        self.x_middle = 0.5 * (xs.min() + xs.max())
        # Room below the chains for the length scale.
        self.y_range = (ys.min() - margin - 0.25 * scale, ys.max() + margin)

    def aspect(self):
        """Return height / width of the drawing."""
        return (self.y_range[1] - self.y_range[0]) / (self.x_range[1] - self.x_range[0])

    def draw(self, ax, colors):
        """Draw every snapshot into ``ax``."""
        chain = self.config.chain
        f, h = self.f, self.h
        for j, t in enumerate(self.times):
            dx = j * self.spacing
            for i in range(chain.N):
                ax.plot([f[j, i, 0] + dx, h[j, i, 0] + dx], [f[j, i, 1], h[j, i, 1]],
                        color=colors[i], linewidth=4, solid_capstyle='round')
            # A prismatic joint's travel: from the distal end to the next proximal one.
            starts = np.concatenate([self.ref[j:j + 1, :2] if not chain.mobile
                                     else np.zeros((0, 2)), h[j, :-1, :2]])
            ends = f[j, (0 if not chain.mobile else 1):, :2]
            for start, end in zip(starts, ends):
                if np.hypot(*(end - start)) > 1e-9:
                    ax.plot([start[0] + dx, end[0] + dx], [start[1], end[1]], color='0.55',
                            linewidth=1.2, linestyle='--')
            joints = np.concatenate([f[j, 1:, :2], h[j, :-1, :2]])
            ax.plot(joints[:, 0] + dx, joints[:, 1], 'o', markersize=4,
                    markerfacecolor='white', markeredgecolor='0.2', linestyle='none')
            x0, y0, theta = self.ref[j]
            length = self.arrow
            for angle, color in ((theta, 'tab:red'), (theta + np.pi / 2, 'tab:green')):
                ax.annotate('', xy=(x0 + dx + length * np.cos(angle),
                                    y0 + length * np.sin(angle)), xytext=(x0 + dx, y0),
                            arrowprops={'arrowstyle': '->', 'color': color, 'linewidth': 1.2})
            if not chain.mobile:
                ax.plot(x0 + dx, y0, marker='^', color='black', markersize=9)
            ax.annotate(f't = {t:.2f} s', (dx + self.x_middle, self.y_range[1]),
                        xytext=(0, 3), textcoords='offset points', ha='center', va='bottom',
                        fontsize=9, annotation_clip=False)
        self._draw_ends(ax)
        self._draw_scale(ax)
        ax.set_xlim(*self.x_range)
        ax.set_ylim(*self.y_range)
        ax.set_aspect('equal', adjustable='box', anchor='S')
        ax.set_xticks([])
        ax.set_yticks([])
        for side in ax.spines.values():
            side.set_visible(False)
        where = (f'in the body frame \u03b2 ({self.config.body_frame.frame.kind}; red x, green y)'
                 if chain.mobile else 'in the fixed frame (triangle: joint 1)')
        ax.set_title(f'configurations {where}', fontsize=10, pad=18)

    def _draw_ends(self, ax):
        """Mark the tail (f_1) and the head (h_N) of every snapshot; name them on the first."""
        for j in range(len(self.times)):
            dx = j * self.spacing
            tail, head = self.f[j, 0, :2], self.h[j, -1, :2]
            ax.plot(tail[0] + dx, tail[1], marker='s', markersize=5, color='0.2',
                    markerfacecolor='white', linestyle='none')
            ax.plot(head[0] + dx, head[1], marker='o', markersize=6, color='0.2',
                    linestyle='none')
            if j == 0:
                for point, text in ((tail, 'tail'), (head, 'head')):
                    ax.annotate(text, (point[0], point[1]), xytext=(0, -10),
                                textcoords='offset points', ha='center', va='top',
                                fontsize=8, color='0.2')

    def _draw_scale(self, ax):
        """Draw a length scale (a bar of a round length in metres) under the first snapshot."""
        length = self.scale_bar
        x0, y = self.x_range[0] + 0.02 * (self.x_range[1] - self.x_range[0]), (
            self.y_range[0] + 0.08 * (self.y_range[1] - self.y_range[0]))
        ax.plot([x0, x0 + length], [y, y], color='black', linewidth=2,
                solid_capstyle='butt')
        ax.annotate(f'{length:g} m', (x0 + length, y), xytext=(4, 0),
                    textcoords='offset points', ha='left', va='center', fontsize=8)


def scale_bar_length(scale):
    """Return a round length (1, 2 or 5 times a power of ten) at most ``scale`` metres."""
    power = 10.0 ** np.floor(np.log10(scale))
    return float(max(m for m in (1.0, 2.0, 5.0) if m * power <= scale * (1 + 1e-12)) * power)


def describe(config):
    """Return a one-line description of a config's chain, for a title."""
    chain = config.chain
    names = chain.link_names
    links = ', '.join(names) if len(names) <= 6 else f'{names[0]}, ..., {names[-1]}'
    return (f'{chain.N}-link {chain.base} chain [{links}], body frame '
            f'{config.body_frame.frame.kind} ({config.body_frame.name})')


def plot_run(path, config, run, period=None, snapshots=6, title=None, span=None, world=None):
    """
    Draw a run and save it as PNG.

    :param path: output file (``.png``)
    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
    :param run: :class:`~planar_kinematics.offline.bags.Run`; ``run.joints`` may be None
    :param period: gait period in seconds: the snapshots cover one period
    :param snapshots: how many configurations to draw
    :param title: figure title (e.g. naming the bag and params file), above a line
        describing the chain; None: that line only
    :param span: plot only the first ``span`` seconds (None: everything)
    :param world: the odometry of beta, (stamps ``(K,)``, world poses ``(K, 3)``, ...), or None:
        adds the world-frame path of beta and the links over the run
    :return: ``path``
    :raises InputError: when the run has no twists and no joint states
    """
    chain = config.chain
    topics = [topic for topic in plotted_topics(config) if topic.topic in run.twists]
    joints = run.joints if run.joints is not None and len(run.joints.t) else None
    if not topics and joints is None:
        raise InputError('nothing to plot: no joint states and no twists of this params file')
    t0 = min([run.twists[topic.topic].t[0] for topic in topics]
             + ([joints.t[0]] if joints is not None else []))

    def window(series):
        keep = series.t - t0 <= span if span is not None else slice(None)
        return series.t[keep] - t0, series.values[keep]

    colors = link_colors(chain.N)
    width, plot_height, snaps = 10.0, 1.9, None
    heights = [plot_height] * len(COMPONENTS)
    if joints is not None:
        snaps = _Snapshots(config, joints.t, joints.values,
                           snapshot_indices(joints.t, snapshots, period), t0)
        # The drawing spans the plots' width (~80 % of the figure) at equal aspect.
        # (plus room for the title and the time labels above it).
        heights.insert(0, float(np.clip(0.8 * width * snaps.aspect(), 0.35, 3.6)) + 0.45)
    path_in_world = None
    if world is not None and joints is not None and len(world[0]):
        path_in_world = _path_in_world(config, joints, world)
        heights.insert(1 if snaps is not None else 0, 3.2)
    figure = Figure(figsize=(width, sum(heights) + 0.9), layout='constrained')
    FigureCanvasAgg(figure)
    grid = figure.add_gridspec(len(heights), 1, height_ratios=heights)
    if snaps is not None:
        snaps.draw(figure.add_subplot(grid[0]), colors)
    if path_in_world is not None:
        _draw_path_in_world(figure.add_subplot(grid[1 if snaps is not None else 0]), config,
                            path_in_world, joints.t, period)
    _draw_velocities(figure, [grid[k] for k in range(len(heights) - len(COMPONENTS),
                                                     len(heights))],
                     run, topics, window, snaps, span, colors)
    # Always name the chain, so that a figure says what it shows without its file name.
    figure.suptitle(f'{title}\n{describe(config)}' if title else describe(config), fontsize=11)
    figure.savefig(path, dpi=100)
    return path


def _path_in_world(config, joints, world):
    """Return (beta's world poses ``(K, 3)``, the links' ``world_poses``) at the K joint states."""
    # beta's odometry at the joint-state stamps (the node stamps it with them).
    beta = np.stack([np.interp(joints.t, world[0], world[1][:, k]) for k in range(3)],
                    axis=-1)
    return beta, world_poses(config, joints.values, beta)


def _draw_path_in_world(ax, config, path_in_world, t, period):
    """
    Draw a :func:`_path_in_world` of joint-state times ``t`` on ``ax``.

    :param period: gait period in seconds, which spaces the drawn chains by
        cycle, or None
    """
    samples = None
    if period:
        samples = max(1, int(round(period / max(np.median(np.diff(t)), 1e-9))))
    draw_world_path(ax, config, *path_in_world, samples)
    ax.set_title('world-frame path of β (odometry) and the links', fontsize=10)


def _draw_velocities(figure, cells, run, topics, window, snaps, span, colors):
    """Draw one plot per twist component in ``cells``, the snapshot times marked, a legend."""
    axes = []
    for c, (_, label) in enumerate(COMPONENTS):
        ax = figure.add_subplot(cells[c], sharex=axes[0] if axes else None)
        axes.append(ax)
        for topic in topics:
            t, values = window(run.twists[topic.topic])
            if topic.link is None:
                ax.plot(t, values[:, c], color='black', linestyle='--', linewidth=1.6,
                        label=f'\u03b2 ({topic.frame_id})')
            else:
                ax.plot(t, values[:, c], color=colors[topic.link], linewidth=1.4,
                        label=topic.frame_id)
        if snaps is not None:
            for t in snaps.times:
                if span is None or t <= span:
                    ax.axvline(t, color='0.6', linestyle=':', linewidth=0.8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if c < len(COMPONENTS) - 1:
            ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel('t [s]')
    if not topics:
        axes[0].set_title('no twists in the bag', fontsize=10)
        return
    point = next((t.point for t in topics if t.point is not None), None)
    frames = f'link {POINTS[point]} frames and ' if point is not None else ''
    axes[0].set_title(f'body velocities of the {frames}\u03b2', fontsize=10)
    handles, labels = axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, loc='outside right center', fontsize=8, frameon=False)


# -- the swimmer in the world (twist.source connection, planar_kinematics_gait) ----

def draw_world_path(ax, config, beta, links, period_samples, snapshots_per_cycle=4):
    """
    Draw the world-frame path of beta and the chain every so often over the cycles.

    :param beta: world poses of beta ``(K, 3)``
    :param links: world poses of the links' medial frames ``(K, N, 3)``
    :param period_samples: samples per gait cycle (None: snapshots spread over all)
    """
    chain = config.chain
    colors = link_colors(chain.N)
    K = len(beta)
    step = max(1, (period_samples or K) // snapshots_per_cycle)
    half = 0.5 * chain.link_lengths
    for k in range(0, K, step):
        fade = 0.25 + 0.75 * k / max(K - 1, 1)
        for i in range(chain.N):
            x, y, theta = links[k, i]
            dx, dy = half[i] * np.cos(theta), half[i] * np.sin(theta)
            ax.plot([x - dx, x + dx], [y - dy, y + dy], color=colors[i], alpha=fade,
                    linewidth=3, solid_capstyle='round')
    ax.plot(beta[:, 0], beta[:, 1], color='black', linewidth=1.4, label='\u03b2')
    if period_samples:
        ends = beta[::period_samples]
        ax.plot(ends[:, 0], ends[:, 1], 'o', color='black', markersize=4,
                label='\u03b2 at each cycle start')
    ax.set_aspect('equal', adjustable='datalim')
    ax.grid(True, alpha=0.3)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(loc='best', fontsize=8, frameon=False)


def world_poses(config, r, beta):
    """Return the world poses of the links' medial frames ``(K, N, 3)`` from beta's ``(K, 3)``."""
    g = config.chain.forward_kinematics(r).g
    g_b = se2.compose(beta, se2.inverse(config.body_frame.frame.beta(r)))
    return se2.compose(g_b[:, None, :], g)


def plot_swim(path, config, swim, period_samples, title=None):
    """
    Draw a :class:`~planar_kinematics.locomotion.swim.Swim` (world path and cost rate) as a PNG.

    :return: ``path``
    """
    figure = Figure(figsize=(10.0, 7.5), layout='constrained')
    FigureCanvasAgg(figure)
    grid = figure.add_gridspec(2, 1, height_ratios=[3.0, 1.2])
    ax = figure.add_subplot(grid[0])
    draw_world_path(ax, config, swim.beta, swim.links, period_samples)
    ax.set_title('world-frame path of \u03b2 and the links (from the identity)', fontsize=10)
    ax = figure.add_subplot(grid[1])
    middle = 0.5 * (swim.t[:-1] + swim.t[1:])
    if swim.cost_rate is None:   # wheeled: no cost, draw the shape instead
        for j, name in enumerate(config.chain.joint_names):
            ax.plot(swim.t, swim.r[:, j], linewidth=1.4, label=name)
        ax.set_ylabel('shape r')
    else:
        rate = swim.cost_rate
        mean = swim.cost / (swim.t[-1] - swim.t[0])
        power = swim.power is not None
        ax.plot(middle, rate, color='tab:purple', linewidth=1.4)
        ax.axhline(mean, color='0.4', linestyle='--', linewidth=1.0,
                   label=f'mean {mean:.4g} ' + ('W' if power else 'kg^0.5 m/s'))
        ax.set_ylabel('power [W]' if power else 'metric speed\n[kg^0.5 m/s]')
    ax.set_xlabel('t [s]')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='best', fontsize=8, frameon=False)
    figure.suptitle(f'{title}\n{describe(config)}' if title else describe(config), fontsize=11)
    figure.savefig(path, dpi=100)
    return path

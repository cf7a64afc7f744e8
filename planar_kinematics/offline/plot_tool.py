"""
planar_kinematics_plot: a PNG of a bag's configurations and body velocities.

The bag may hold joint states (then the twists are recorded ones if present,
else computed as the node would), or only the node's twists (then only those
are drawn)::

    planar_kinematics_plot --params config/three_link_swimmer.yaml --bag BAG --output run.png

``connection`` draws the constraint curvature (height functions) of the local connection
over two shape variables, with the connection's rows as arrows and a gait file's loop
on top, and can write the grid and values as .npz::

    planar_kinematics_plot connection --params config/swimmer_viscous.yaml
        --gait gait.yaml --output heights.png --data heights.npz

(``--out`` is the old spelling of ``--output``: it still works, with a warning.)
"""

import math
from pathlib import Path
import sys

import numpy as np

from planar_kinematics.locomotion.curvature import height_functions
from planar_kinematics.locomotion.optimize import check_tabulated, DEFAULT_RANGE
from planar_kinematics.offline import cli, recorded
from planar_kinematics.offline.bags import BagError, read_run
from planar_kinematics.offline.errors import InputError
from planar_kinematics.offline.height_plot import plot_height_functions
from planar_kinematics.offline.plotting import plot_run
from planar_kinematics.pipeline.config.parameters import config_from_file
from rosbags.rosbag2 import ReaderError

PROG = 'planar_kinematics_plot'


class PlotVerb(cli.Verb):
    """The main command: a bag's configurations and body velocities."""

    errors = (BagError, ReaderError)

    def add_arguments(self, parser):
        """Add the bag, the params file, the PNG and what to draw."""
        cli.add_params(parser)
        parser.add_argument('--bag', required=True, help='rosbag2 directory (or .mcap/.db3)')
        cli.add_output_png(parser)
        cli.add_topics(parser, ', used when the twists are computed')
        parser.add_argument('--period', type=cli.positive_seconds, default=None,
                            metavar='SECONDS', help='gait period: the snapshots cover one '
                            'period (default: the whole bag)')
        parser.add_argument('--span', type=cli.positive_seconds, default=None,
                            metavar='SECONDS',
                            help='plot the velocities of only the first SECONDS (default: all)')
        parser.add_argument('--snapshots', type=int, default=6, metavar='K',
                            help='configurations to draw (default: %(default)s)')
        parser.add_argument('--title', default=None,
                            help='figure title (default: the bag name)')

    def main(self, args):
        """Plot the bag; print what was drawn."""
        if args.snapshots < 1:
            raise cli.UsageError(f'--snapshots {args.snapshots}: must be at least 1')
        config = config_from_file(args.params)
        recorded.check_replay(args.bag, args.params, cli.warning(PROG))
        run = read_run(args.bag, config, args.joint_states, args.body_twist)
        plot_run(args.output, config, run, period=args.period, snapshots=args.snapshots,
                 title=args.title or f'{Path(args.bag).name} ({Path(args.params).name})',
                 span=args.span)
        drawn = 'configurations and ' if run.joints is not None else ''
        print(f'{PROG}: {drawn}{len(run.twists)} {run.source} twist topics -> {args.output}')


class ConnectionVerb(cli.Verb):
    """``connection``: the height functions of the local connection over two shape variables."""

    name = 'connection'
    summary = ('the x, y and theta height functions (constraint curvature) of the local '
               'connection, with a gait loop on top')
    description = ('Plot the x, y and theta height functions (constraint curvature D(-A) of the '
                   'local connection in beta) over the first two shape variables, with the rows '
                   'of -A as arrows and a gait loop on top.')

    def add_arguments(self, parser):
        """Add the params file, the grid, the gait and the outputs."""
        cli.add_params(parser, text="the node's params file: chain, body frame, physics.*")
        parser.add_argument('--gait', default=None, metavar='GAIT.yaml',
                            help='a gait file (planar_kinematics_gait optimize) to draw on top')
        parser.add_argument('--range', type=float, default=DEFAULT_RANGE, metavar='R',
                            dest='extent', help='the grid spans [-R, R] rad on each axis '
                            '(default: 2 pi / 3)')
        parser.add_argument('--points', type=int, default=61, metavar='K',
                            help='grid nodes per axis (default: %(default)s)')
        parser.add_argument('--slice', type=float, nargs='+', default=None, metavar='V',
                            dest='slice_values', help='chains with more than two shape '
                            'variables: the values of the others, in joint order '
                            '(default: zeros)')
        cli.add_output_png(parser)
        parser.add_argument('--data', default=None, metavar='FILE.npz', type=cli.suffixed('.npz'),
                            help='also write r1, r2, ccf, A, blank, frame and slice as .npz')

    def main(self, args):
        """Compute and plot the height functions; print what was written."""
        if not 0.0 < args.extent < math.inf:
            raise cli.UsageError(f'--range {args.extent}: must be positive and finite (rad)')
        if not 2 <= args.points <= 1001:
            raise cli.UsageError(f'--points {args.points}: must be in 2..1001')
        config = cli.mobile_config(config_from_file(args.params), args.params,
                                   'a fixed chain has no local connection')
        chain = config.chain
        gait = None if args.gait is None else cli.gait_file_for(
            args.gait, chain.joint_names, '--gait')
        check_tabulated(config, max([args.extent] + [abs(v) for v in args.slice_values or []]),
                        'extent')
        with np.errstate(all='ignore'):
            heights = height_functions(config, args.extent, args.points, args.slice_values)
        blank = blank_shapes(config, heights)
        if args.data is not None:
            # NaN-free: a blank shape's values are 0 and ``blank`` marks it.
            blank_at = ~(np.all(np.isfinite(heights.ccf), axis=0)
                         & np.all(np.isfinite(heights.A), axis=(0, 1)))
            np.savez(args.data, r1=heights.r1, r2=heights.r2,
                     ccf=np.where(blank_at, 0.0, heights.ccf),
                     A=np.where(blank_at, 0.0, heights.A), blank=blank_at,
                     frame=np.array(heights.frame), slice=heights.slice)
        sliced = ''.join(f', {name} = {v:g}'
                         for name, v in zip(chain.joint_names[2:], heights.slice))
        plot_height_functions(args.output, heights, chain.joint_names[:2], gait,
                              title=f'{Path(args.params).name}: body frame {heights.frame}'
                              f'{sliced}' + (f', gait {Path(args.gait).name}' if gait else ''))
        written = args.output + (f' and {args.data}' if args.data else '')
        print(f'{PROG}: height functions of {chain.joint_names[0]} -> {chain.joint_names[1]} '
              f'({args.points} x {args.points}, body frame {heights.frame}) -> {written}')
        if blank:
            print(f'{PROG}: {blank}')


def blank_shapes(config, heights):
    """
    Return a line saying which grid points are blank (no connection there), or ''.

    The wheeled model's singular shapes and a table's shapes off its grid (or without
    an estimate) have no connection: NaN in the data, blank in the figure.  Any other
    value that is not finite is refused.

    :raises InputError: when a model that has a connection everywhere gives a NaN, or
        no grid point has one
    """
    finite = (np.all(np.isfinite(heights.ccf), axis=0)
              & np.all(np.isfinite(heights.A), axis=(0, 1)))
    if finite.all():
        return ''
    physics = config.physics.model
    why = {'wheeled': 'singular shapes of physics.model wheeled: the wheels do not fix the '
           'body velocity there', 'table': 'shapes off the grid of physics.connection_table, '
           'or without an estimate'}.get(physics.model)
    if why is None or not finite.any():
        raise InputError('the connection is not finite on the grid: a smaller --range')
    return f'{int((~finite).sum())} of {finite.size} grid points blank ({why})'


main = cli.Tool(PROG, "Plot a chain's configurations over a cycle and the body velocities of "
                'its links and body frame from a bag; or, with connection, the height '
                'functions of its local connection.', [PlotVerb(), ConnectionVerb()])


if __name__ == '__main__':
    sys.exit(main())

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
        --gait gait.yaml --out heights.png --data heights.npz
"""

import argparse
import math
from pathlib import Path
import sys

import numpy as np

from planar_kinematics.locomotion.curvature import height_functions
from planar_kinematics.locomotion.gait import read_gait_file
from planar_kinematics.locomotion.optimize import check_tabulated, DEFAULT_RANGE
from planar_kinematics.offline.bags import BagError, read_run
from planar_kinematics.offline.height_plot import plot_height_functions
from planar_kinematics.offline.plotting import plot_run
from planar_kinematics.pipeline.parameters import config_from_file
from rosbags.rosbag2 import ReaderError

PROG = 'planar_kinematics_plot'


def build_parser():
    """Return the command-line parser."""
    parser = argparse.ArgumentParser(
        prog=PROG, description="Plot a chain's configurations over a cycle and the body "
        'velocities of its links and body frame from a bag.')
    parser.add_argument('--params', required=True, metavar='PARAMS.yaml',
                        help="the node's params file (e.g. config/three_link_swimmer.yaml)")
    parser.add_argument('--bag', required=True, help='rosbag2 directory (or .mcap/.db3)')
    parser.add_argument('--output', required=True, metavar='FILE.png', help='PNG to write')
    parser.add_argument('--joint-states', default='/joint_states', metavar='TOPIC',
                        help='sensor_msgs/msg/JointState topic (default: %(default)s)')
    parser.add_argument('--body-twist', default='/body_twist', metavar='TOPIC',
                        help='geometry_msgs/msg/TwistStamped topic of a mobile chain, used when '
                        'the twists are computed (default: %(default)s)')
    parser.add_argument('--period', type=float, default=None, metavar='SECONDS',
                        help='gait period: the snapshots cover one period (default: the '
                        'whole bag)')
    parser.add_argument('--span', type=float, default=None, metavar='SECONDS',
                        help='plot the velocities of only the first SECONDS (default: all)')
    parser.add_argument('--snapshots', type=int, default=6, metavar='K',
                        help='configurations to draw (default: %(default)s)')
    parser.add_argument('--title', default=None, help='figure title (default: the bag name)')
    return parser


def build_connection_parser():
    """Return the parser of the connection subcommand."""
    parser = argparse.ArgumentParser(
        prog=f'{PROG} connection', description='Plot the x, y and theta height functions '
        '(constraint curvature D(-A) of the local connection in beta) over the first two '
        'shape variables, with the rows of -A as arrows and a gait loop on top.')
    parser.add_argument('--params', required=True, metavar='PARAMS.yaml',
                        help="the node's params file: chain, body frame, physics.*")
    parser.add_argument('--gait', default=None, metavar='GAIT.yaml',
                        help='a gait file (planar_kinematics_gait optimize) to draw on top')
    parser.add_argument('--range', type=float, default=DEFAULT_RANGE, metavar='R',
                        dest='extent', help='the grid spans [-R, R] rad on each axis '
                        '(default: 2 pi / 3)')
    parser.add_argument('--points', type=int, default=61, metavar='K',
                        help='grid nodes per axis (default: %(default)s)')
    parser.add_argument('--slice', type=float, nargs='+', default=None, metavar='V',
                        help='chains with more than two shape variables: the values of the '
                        'others, in joint order (default: zeros)')
    parser.add_argument('--out', '--output', required=True, metavar='FILE.png', dest='out',
                        help='PNG to write')
    parser.add_argument('--data', default=None, metavar='FILE.npz',
                        help='also write r1, r2, ccf, A, frame and slice as .npz')
    return parser


def connection_main(argv):
    """Run ``connection``; exit status 0 on success, 1 on any error (one line on stderr)."""
    parser = build_connection_parser()
    args = parser.parse_args(argv)
    if not 0.0 < args.extent < math.inf:
        parser.error(f'--range {args.extent}: must be positive and finite (rad)')
    if not 2 <= args.points <= 1001:
        parser.error(f'--points {args.points}: must be in 2..1001')
    if Path(args.out).suffix.lower() != '.png':
        parser.error(f'--out {args.out}: must end in .png')
    if args.data is not None and Path(args.data).suffix.lower() != '.npz':
        parser.error(f'--data {args.data}: must end in .npz')
    try:
        config = config_from_file(args.params)
        chain = config.chain
        if not chain.mobile:
            raise ValueError(f'{args.params}: chain.base is fixed: a fixed chain has no local '
                             'connection')
        gait = None
        if args.gait is not None:
            gait = read_gait_file(args.gait)
            if list(gait.joint_names) != list(chain.joint_names):
                raise ValueError(f'--gait {args.gait}: joint_names {list(gait.joint_names)} '
                                 f'are not chain.joint_names {list(chain.joint_names)}')
        check_tabulated(config, max([args.extent] + [abs(v) for v in args.slice or []]))
        with np.errstate(all='ignore'):
            heights = height_functions(config, args.extent, args.points, args.slice)
        if not (np.all(np.isfinite(heights.ccf)) and np.all(np.isfinite(heights.A))):
            raise ValueError('the connection is not finite on the grid: a smaller --range')
        if args.data is not None:
            np.savez(args.data, r1=heights.r1, r2=heights.r2, ccf=heights.ccf, A=heights.A,
                     frame=np.array(heights.frame), slice=heights.slice)
        sliced = ''.join(f', {name} = {v:g}'
                         for name, v in zip(chain.joint_names[2:], heights.slice))
        plot_height_functions(args.out, heights, chain.joint_names[:2], gait,
                              title=f'{Path(args.params).name}: body frame {heights.frame}'
                              f'{sliced}' + (f', gait {Path(args.gait).name}' if gait else ''))
    except (ValueError, OSError) as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    written = args.out + (f' and {args.data}' if args.data else '')
    print(f'{PROG}: height functions of {chain.joint_names[0]} -> {chain.joint_names[1]} '
          f'({args.points} x {args.points}, body frame {heights.frame}) -> {written}')
    return 0


def main(argv=None):
    """Run the command line; exit status 0 on success, 1 on any error (one line on stderr)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ['connection']:
        return connection_main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.snapshots < 1:
        parser.error(f'--snapshots {args.snapshots}: must be at least 1')
    for option in ('period', 'span'):
        value = getattr(args, option)
        if value is not None and not 0.0 < value < math.inf:
            parser.error(f'--{option} {value}: must be positive and finite (seconds)')
    if Path(args.output).suffix.lower() != '.png':
        parser.error(f'--output {args.output}: must end in .png')
    try:
        config = config_from_file(args.params)
        run = read_run(args.bag, config, args.joint_states, args.body_twist)
        plot_run(args.output, config, run, period=args.period, snapshots=args.snapshots,
                 title=args.title or f'{Path(args.bag).name} ({Path(args.params).name})',
                 span=args.span)
    except (BagError, ValueError, ReaderError, OSError) as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    drawn = 'configurations and ' if run.joints is not None else ''
    print(f'{PROG}: {drawn}{len(run.twists)} {run.source} twist topics -> {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

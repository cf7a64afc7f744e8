"""
planar_kinematics_plot: a PNG of a bag's configurations and body velocities.

The bag may hold joint states (then the twists are recorded ones if present,
else computed as the node would), or only the node's twists (then only those
are drawn)::

    planar_kinematics_plot --params config/three_link_swimmer.yaml --bag BAG --output run.png
"""

import argparse
import math
from pathlib import Path
import sys

from planar_kinematics.offline.bags import BagError, read_run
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


def main(argv=None):
    """Run the command line; exit status 0 on success, 1 on any error (one line on stderr)."""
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

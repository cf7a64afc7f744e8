"""
planar_kinematics_bag: the node's computation over a recorded bag, into a new bag.

Reads joint states (and, for a mobile chain, the body twist) from a rosbag2,
answers every joint state as the node would (:func:`planar_kinematics.bags.replay`)
and writes the node's topics, ``/link_twists/<frame>`` and ``/body_frame/twist``
(geometry_msgs/msg/TwistStamped, header stamps = the joint states' stamps)::

    planar_kinematics_bag --params config/three_link_swimmer.yaml INPUT_BAG OUTPUT_BAG
"""

import argparse
import shutil
import sys

from planar_kinematics.bags import (add_connection, BagError, input_connections, output_topics,
                                    Progress, reading, replay, TWIST_STAMPED, twist_stamped,
                                    typestore, writing)
from planar_kinematics.parameters import config_from_file
from rosbags.rosbag2 import ReaderError, WriterError

PROG = 'planar_kinematics_bag'
# Below this many input messages the run is too short for a progress bar.
PROGRESS_MIN_MESSAGES = 2000


def build_parser():
    """Return the command-line parser."""
    parser = argparse.ArgumentParser(
        prog=PROG, description='Compute the body velocities of every link frame and of the '
        'body frame from a bag of joint states (and body twists), as kinematics_node would, '
        'and write them to a new bag.')
    parser.add_argument('--params', required=True, metavar='PARAMS.yaml',
                        help="the node's params file (e.g. config/three_link_swimmer.yaml)")
    parser.add_argument('input', metavar='INPUT_BAG', help='rosbag2 directory (or .mcap/.db3)')
    parser.add_argument('output', metavar='OUTPUT_BAG', help='new rosbag2 directory to write')
    parser.add_argument('--joint-states', default='/joint_states', metavar='TOPIC',
                        help='sensor_msgs/msg/JointState topic (default: %(default)s)')
    parser.add_argument('--body-twist', default='/body_twist', metavar='TOPIC',
                        help='geometry_msgs/msg/TwistStamped topic of a mobile chain '
                        '(default: %(default)s)')
    parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap',
                        help='storage of the output bag (default: %(default)s)')
    parser.add_argument('--progress', action=argparse.BooleanOptionalAction, default=None,
                        help='progress bar on stderr (default: on a terminal, for bags of '
                        f'{PROGRESS_MIN_MESSAGES} messages or more)')
    return parser


def convert(args, stdout=sys.stdout, stderr=sys.stderr):
    """
    Run the conversion described by parsed arguments; print a summary.

    :return: the number of twists written
    :raises BagError: for any bag or topic problem
    :raises ValueError: for an invalid params file
    """
    config = config_from_file(args.params)
    topics = output_topics(config)
    counts = {}
    with reading(args.input) as reader:
        joints, twists = input_connections(reader, config, args.joint_states, args.body_twist)
        total = sum(c.msgcount for c in joints + twists)
        enabled = args.progress if args.progress is not None else (
            stderr.isatty() and total >= PROGRESS_MIN_MESSAGES)
        progress = Progress(total, 'replaying', stream=stderr, enabled=enabled)
        written, created = 0, False
        serialize = typestore().serialize_cdr
        try:
            with writing(args.output, args.storage) as writer:
                created = True
                connections = [add_connection(writer, topic.topic, TWIST_STAMPED)
                               for topic in topics]
                for timestamp, (sec, nanosec), links, beta in replay(
                        reader, config, args.joint_states, args.body_twist, progress, counts):
                    for topic, connection in zip(topics, connections):
                        xi = beta if topic.point is None else links[topic.point][topic.link]
                        message = twist_stamped(sec, nanosec, topic.frame_id, xi)
                        writer.write(connection, timestamp, serialize(message, TWIST_STAMPED))
                    written += 1
        except BaseException:
            if created:   # never remove what was there before
                shutil.rmtree(args.output, ignore_errors=True)
            raise
    outcomes = counts['outcomes']
    summary = (f'{PROG}: {counts["joint_states"]} joint states'
               + (f', {counts["body_twists"]} body twists' if config.chain.mobile else '')
               + f' -> {written} updates, {written * len(topics)} twists on {len(topics)} '
               f'topics')
    print(summary, file=stdout)
    for outcome, reason in counts['reasons'].items():
        print(f'  skipped {outcomes[outcome]} joint state(s): {reason}', file=stdout)
    if written == 0:
        shutil.rmtree(args.output, ignore_errors=True)
        reason = next(iter(counts['reasons'].values()), 'the bag has no joint states')
        raise BagError(f'no twists computed, no bag written: {reason}')
    print(f'wrote {args.output}', file=stdout)
    return written * len(topics)


def main(argv=None):
    """Run the command line; exit status 0 on success, 1 on any error (one line on stderr)."""
    args = build_parser().parse_args(argv)
    try:
        convert(args)
    except (BagError, ValueError, ReaderError, WriterError, OSError) as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f'{PROG}: interrupted, no bag written', file=sys.stderr)
        return 130
    return 0


if __name__ == '__main__':
    sys.exit(main())

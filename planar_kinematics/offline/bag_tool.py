"""
planar_kinematics_bag: the node's computation over recorded bags, into new bags.

Reads joint states (and, for a mobile chain, the body twist) from a rosbag2,
answers every joint state as the node would (:func:`planar_kinematics.offline.bags.replay_chunks`
runs the node's own per-message :class:`~planar_kinematics.pipeline.update.Pipeline`)
and writes the node's twist topics, ``/link_twists/<frame>`` and
``/body_frame/twist`` (geometry_msgs/msg/TwistStamped, header stamps = the
joint states' stamps)::

    planar_kinematics_bag --params config/three_link_swimmer.yaml INPUT_BAG OUTPUT_BAG
    planar_kinematics_bag --params P.yaml BAG1 BAG2 ... --output-dir DIR [--jobs 2]

With ``--output-dir`` each bag is written to ``DIR/<its name>``; where input
names collide (every demo run names its bag ``bag``), to ``DIR/<parent>_<name>``
(more of the path where that still collides), and the tool says so.  The
node's other outputs (odometry, poses, markers, Jacobians, link_twists_all,
TF) are not written; the tool says which of them the params file enables.
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import io
import multiprocessing
import os
from pathlib import Path
import shutil
import sys

from planar_kinematics.offline.bags import (add_connection, BagError, input_connections,
                                            output_topics, reading, replay_chunks, TWIST_STAMPED,
                                            TwistTemplate, writing)
from planar_kinematics.pipeline.parameters import config_from_file
from rosbags.rosbag2 import ReaderError, WriterError
from tqdm import tqdm

PROG = 'planar_kinematics_bag'
# Below this many input messages the run is too short for a progress bar.
PROGRESS_MIN_MESSAGES = 2000
ERRORS = (BagError, ValueError, ReaderError, WriterError, OSError)


def build_parser():
    """Return the command-line parser."""
    parser = argparse.ArgumentParser(
        prog=PROG, description='Compute the body velocities of every link frame and of the '
        'body frame from bags of joint states (and body twists), as kinematics_node would, '
        'and write them to new bags: INPUT_BAG OUTPUT_BAG, or INPUT_BAG... --output-dir DIR.')
    parser.add_argument('--params', required=True, metavar='PARAMS.yaml',
                        help="the node's params file (e.g. config/three_link_swimmer.yaml)")
    parser.add_argument('bags', nargs='+', metavar='BAG',
                        help='INPUT_BAG OUTPUT_BAG (rosbag2 directories, or .mcap/.db3 input '
                        'files); with --output-dir, every BAG is an input')
    parser.add_argument('--output-dir', metavar='DIR', default=None,
                        help='write each input bag to DIR/<its name>, or DIR/<parent>_<name> '
                        'where input names collide (DIR is created if missing)')
    parser.add_argument('--jobs', '-j', type=int, default=1, metavar='J',
                        help='bags converted in parallel processes (default: %(default)s)')
    parser.add_argument('--joint-states', default='/joint_states', metavar='TOPIC',
                        help='sensor_msgs/msg/JointState topic (default: %(default)s)')
    parser.add_argument('--body-twist', default='/body_twist', metavar='TOPIC',
                        help='geometry_msgs/msg/TwistStamped topic of a mobile chain '
                        '(default: %(default)s)')
    parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap',
                        help='storage of the output bags (default: %(default)s)')
    parser.add_argument('--progress', action=argparse.BooleanOptionalAction, default=None,
                        help='a progress bar per bag on stderr (default: on a terminal, for '
                        f'bags of {PROGRESS_MIN_MESSAGES} messages or more)')
    return parser


def bag_name(source):
    """Return the name of an input bag: its directory's, or its file's without .mcap/.db3."""
    return source.stem if source.suffix in ('.mcap', '.db3') else source.name


def output_names(sources):
    """
    Return one distinct output name per input bag.

    A bag keeps its own name (:func:`bag_name`) unless another input has the
    same; those are named ``<parent>_<name>``, taking more of their path
    (``<grandparent>_<parent>_<name>``, ...) until the names differ; files that
    differ only in their suffix keep it (``run_mcap``, ``run_db3``).  Paths are
    made absolute without resolving links, so ``demo_output/latest/bag`` and the
    run it links to are two names.

    :param sources: the input bags (Paths)
    :return: list of names, in the order of ``sources``
    :raises ValueError: when two inputs are the same path
    """
    parts = [Path(os.path.abspath(source)).parent.parts[1:] + (bag_name(source),)
             for source in sources]
    depth = [1] * len(parts)
    while True:
        names = ['_'.join(path[-d:]) for path, d in zip(parts, depth)]
        clashing = [k for k, name in enumerate(names) if names.count(name) > 1]
        if not clashing:
            return names
        for k in clashing:
            if depth[k] < len(parts[k]):
                depth[k] += 1
            elif parts[k][-1] != sources[k].name.replace('.', '_'):
                # Only the suffix differs (run.mcap, run.db3): it stays, as '_mcap'.
                parts[k] = parts[k][:-1] + (sources[k].name.replace('.', '_'),)
                depth[k] = 1
            else:
                raise ValueError(f'{sources[k]} is given twice')


def jobs_of(parser, args):
    """
    Return ([(input, output)], note) of parsed arguments, or exit with a usage error.

    :return: the pairs, and a one-line note when some outputs were renamed
        because input names collide (None otherwise)
    """
    if args.jobs < 1:
        parser.error(f'--jobs {args.jobs}: must be at least 1')
    if args.output_dir is None:
        if len(args.bags) != 2:
            parser.error(f'{len(args.bags)} bags given: give INPUT_BAG OUTPUT_BAG, or several '
                         'input bags with --output-dir DIR')
        return [(Path(args.bags[0]), Path(args.bags[1]))], None
    directory = Path(args.output_dir)
    sources = [Path(name) for name in args.bags]
    try:
        names = output_names(sources)
    except ValueError as error:
        parser.error(f'{error}: give each input bag once')
    pairs = [(source, directory / name) for source, name in zip(sources, names)]
    renamed = [f'{source} -> {output}' for (source, output) in pairs
               if output.name != bag_name(source)]
    note = None
    if renamed:
        note = (f'{PROG}: input bags share a name, so their outputs are named '
                f'<parent>_<name>: {", ".join(renamed)}')
    return pairs, note


def not_written(config):
    """Return the node outputs ``config`` enables that this tool does not write."""
    outputs = [('odometry', config.odometry_enabled and 'odometry (odom)'),
               ('poses', config.publish_link_poses and 'link poses (link_poses)'),
               ('markers', config.publish_markers and 'markers'),
               ('jacobians', config.publish_jacobians and 'Jacobians (jacobians/*)'),
               ('aggregate', config.publish_aggregate and 'link_twists_all'),
               ('tf', getattr(config, 'tf_enabled', False) and 'TF (tf)')]
    return [text for _, text in outputs if text]


def write_chunk(writer, templates, connections, part):
    """Write one :class:`~planar_kinematics.offline.bags.Chunk`: every topic of each update."""
    columns = [template.messages(part.sec, part.nanosec,
                                 part.beta if template.point is None
                                 else part.links[template.point][:, template.link])
               for template in templates]
    write = writer.write
    for m, timestamp in enumerate(part.timestamps):
        for connection, column in zip(connections, columns):
            write(connection, timestamp, column[m])
    return len(part.timestamps)


def convert(config, source, output, options, stdout=None, stderr=None, position=None):
    """
    Convert one bag; print its summary on ``stdout``.

    :param options: parsed arguments (joint_states, body_twist, storage, progress)
    :param position: line of the progress bar (parallel runs), or None
    :return: the number of twists written
    :raises BagError: for any bag or topic problem
    """
    stdout = sys.stdout if stdout is None else stdout
    stderr = sys.stderr if stderr is None else stderr
    topics = output_topics(config)
    counts = {}
    with reading(source) as reader:
        joints, twists = input_connections(reader, config, options.joint_states,
                                           options.body_twist)
        total = sum(c.msgcount for c in joints + twists)
        enabled = options.progress if options.progress is not None else (
            stderr.isatty() and total >= PROGRESS_MIN_MESSAGES)
        written, created = 0, False
        templates = [TwistTemplate(topic) for topic in topics]
        try:
            with tqdm(total=total, desc=source.name, unit='msg', file=stderr,
                      disable=not enabled, position=position, leave=True, mininterval=0.2,
                      dynamic_ncols=True) as bar, writing(output, options.storage) as writer:
                created = True
                connections = [add_connection(writer, topic.topic, TWIST_STAMPED)
                               for topic in topics]
                for part in replay_chunks(reader, config, options.joint_states,
                                          options.body_twist, bar.update, counts):
                    written += write_chunk(writer, templates, connections, part)
        except BaseException:
            if created:   # never remove what was there before
                shutil.rmtree(output, ignore_errors=True)
            raise
    outcomes = counts['outcomes']
    summary = (f'{PROG}: {source}: {counts["joint_states"]} joint states'
               + (f', {counts["body_twists"]} body twists' if config.chain.mobile else '')
               + f' -> {written} updates, {written * len(topics)} twists on {len(topics)} '
               f'topics')
    print(summary, file=stdout)
    for outcome, reason in counts['reasons'].items():
        print(f'  skipped {outcomes[outcome]} joint state(s): {reason}', file=stdout)
    if written == 0:
        shutil.rmtree(output, ignore_errors=True)
        reason = next(iter(counts['reasons'].values()), 'the bag has no joint states')
        raise BagError(f'{source}: no twists computed, no bag written: {reason}')
    print(f'wrote {output}', file=stdout)
    return written * len(topics)


def _run_one(params, source, output, options, position):
    """Convert one bag in a worker process; return (stdout text, error line or None)."""
    stdout = io.StringIO()
    try:
        # The parent has warned about the params file once already.
        config = config_from_file(params, warn=lambda text: None)
        convert(config, source, output, options, stdout=stdout, position=position)
    except ERRORS as error:
        return stdout.getvalue(), f'{PROG}: error: {error}'
    return stdout.getvalue(), None


def main(argv=None):
    """Run the command line; exit status 0 on success, 1 on any error (one line each on stderr)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    pairs, note = jobs_of(parser, args)
    if note is not None:
        print(note)
    failed = False
    try:
        config = config_from_file(args.params)
        skipped = not_written(config)
        if skipped:
            print(f'{PROG}: warning: the params file enables outputs this tool does not write: '
                  f'{", ".join(skipped)}; it writes the twists only', file=sys.stderr)
        if args.output_dir is not None:
            Path(args.output_dir).mkdir(parents=True, exist_ok=True)
        if args.jobs == 1 or len(pairs) == 1:
            for source, output in pairs:
                try:
                    convert(config, source, output, args)
                except ERRORS as error:
                    print(f'{PROG}: error: {error}', file=sys.stderr)
                    failed = True
        else:
            options = argparse.Namespace(**{k: getattr(args, k) for k in (
                'joint_states', 'body_twist', 'storage', 'progress')})
            context = multiprocessing.get_context('spawn')
            with ProcessPoolExecutor(max_workers=min(args.jobs, len(pairs)),
                                     mp_context=context) as pool:
                futures = [pool.submit(_run_one, args.params, source, output, options, k)
                           for k, (source, output) in enumerate(pairs)]
                for future in futures:
                    text, error = future.result()
                    sys.stdout.write(text)
                    if error:
                        print(error, file=sys.stderr)
                        failed = True
    except ERRORS as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f'{PROG}: interrupted, no bag written', file=sys.stderr)
        return 130
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())

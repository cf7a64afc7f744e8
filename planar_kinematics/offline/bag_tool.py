"""
planar_kinematics_bag: the node's computation over recorded bags, into new bags.

Reads joint states (and, for a mobile chain, the body twist) from a rosbag2,
answers every joint state as the node would (:func:`planar_kinematics.offline.bags.replay_chunks`
runs the node's own per-message :class:`~planar_kinematics.pipeline.runtime.update.Pipeline`)
and writes the node's twist topics, ``/link_twists/<frame>`` and
``/body_frame/twist`` (geometry_msgs/msg/TwistStamped, header stamps = the
joint states' stamps)::

    planar_kinematics_bag --params config/three_link_swimmer.yaml INPUT_BAG OUTPUT_BAG
    planar_kinematics_bag --params P.yaml BAG1 BAG2 ... --output-dir DIR [--jobs 2]
    planar_kinematics_bag --params P.yaml BAG1 ... --output-dir DIR --scheduler tcp://host:8786
    planar_kinematics_bag --params P.yaml INPUT_BAG --table run.parquet
    planar_kinematics_bag --params P.yaml BAG1 ... --output-dir DIR --format parquet

With ``--output-dir`` each bag is written to ``DIR/<its name>``; where input
names collide (every demo run names its bag ``bag``), to ``DIR/<parent>_<name>``
(more of the path where that still collides), and the tool says so.  The
node's other outputs (odometry, poses, markers, Jacobians, link_twists_all,
TF) are not written; the tool says which of them the params file enables.
``--table`` / ``--format parquet|both`` write one Parquet table per bag
(:mod:`planar_kinematics.offline.tables`), instead of or beside the bag;
``--scheduler`` runs one task per bag on a Dask cluster
(:mod:`planar_kinematics.offline.corpus`).
"""

import argparse
import os
from pathlib import Path
import sys

from planar_kinematics.offline import cli, corpus, recorded
from planar_kinematics.offline.bags import BagError
from planar_kinematics.offline.convert import (ERRORS, outputs_of, PROG, PROGRESS_MIN_MESSAGES,
                                               Target)
from planar_kinematics.offline.corpus import ClusterError
from planar_kinematics.offline.errors import InputError
from planar_kinematics.pipeline.config.parameters import config_from_file
from tqdm import tqdm


def add_arguments(parser):
    """Add the bag tool's arguments to ``parser``."""
    cli.add_params(parser)
    parser.add_argument('bags', nargs='+', metavar='BAG',
                        help='INPUT_BAG OUTPUT_BAG (rosbag2 directories, or .mcap/.db3 input '
                        'files), or INPUT_BAG alone with --table; with --output-dir, every BAG '
                        'is an input')
    parser.add_argument('--output-dir', metavar='DIR', default=None,
                        help='write each input bag to DIR/<its name>, or DIR/<parent>_<name> '
                        'where input names collide (DIR is created if missing)')
    parser.add_argument('--jobs', '-j', type=int, default=1, metavar='J',
                        help='bags converted in parallel processes (default: %(default)s)')
    parser.add_argument('--scheduler', metavar='ADDRESS', default=None,
                        help='run one task per bag on the Dask cluster of this scheduler '
                        "(tcp://host:8786; needs the 'cluster' extra) instead of --jobs")
    parser.add_argument('--table', metavar='TABLE.parquet', default=None,
                        help='also (with OUTPUT_BAG) or only (INPUT_BAG alone) write a Parquet '
                        'table of the run: one row per joint state')
    parser.add_argument('--format', choices=('bag', 'parquet', 'both'), default='bag',
                        help='with --output-dir: write DIR/<name> (bag), DIR/<name>.parquet '
                        '(parquet) or both (default: %(default)s)')
    cli.add_topics(parser)
    cli.add_storage(parser, 'storage of the output bags')
    parser.add_argument('--progress', action=argparse.BooleanOptionalAction, default=None,
                        help='a progress bar per bag on stderr (default: on a terminal, for '
                        f'bags of {PROGRESS_MIN_MESSAGES} messages or more)')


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
    :raises InputError: when two inputs are the same path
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
                raise InputError(f'{sources[k]} is given twice')


def jobs_of(args):
    """
    Return ([(input, Target)], note) of parsed arguments.

    :return: the pairs, and a one-line note when some outputs were renamed
        because input names collide (None otherwise)
    :raises UsageError: for options that do not go together
    """
    error = cli.UsageError
    if args.jobs < 1:
        raise error(f'--jobs {args.jobs}: must be at least 1')
    if args.output_dir is None:
        if args.format != 'bag':
            raise error(f'--format {args.format} goes with --output-dir; for one bag give '
                        '--table TABLE.parquet')
        table = None if args.table is None else Path(args.table)
        if table is not None and len(args.bags) == 1:
            return [(Path(args.bags[0]), Target(None, table))], None
        if len(args.bags) != 2:
            raise error(f'{len(args.bags)} bags given: give INPUT_BAG OUTPUT_BAG, INPUT_BAG '
                        '--table TABLE.parquet, or several input bags with --output-dir DIR')
        return [(Path(args.bags[0]), Target(Path(args.bags[1]), table))], None
    if args.table is not None:
        raise error('--table names one table: with --output-dir give --format parquet '
                    '(or both) for DIR/<name>.parquet')
    directory = Path(args.output_dir)
    sources = [Path(name) for name in args.bags]
    try:
        names = output_names(sources)
    except InputError as clash:
        raise error(f'{clash}: give each input bag once') from None
    bag, table = args.format in ('bag', 'both'), args.format in ('parquet', 'both')
    pairs = [(source, Target(directory / name if bag else None,
                             directory / f'{name}.parquet' if table else None))
             for source, name in zip(sources, names)]
    renamed = [f'{source} -> {directory / name}' for source, name in zip(sources, names)
               if name != bag_name(source)]
    note = None
    if renamed:
        note = (f'{PROG}: input bags share a name, so their outputs are named '
                f'<parent>_<name>: {", ".join(renamed)}')
    return pairs, note


def not_written(config, tables=False):
    """
    Return the node outputs ``config`` enables that this tool does not write.

    :param tables: whether every output is a table too (which holds the odometry)
    """
    outputs = [('odometry', config.odometry.enabled and not tables and 'odometry (odom)'),
               ('poses', config.publish.link_poses and 'link poses (link_poses)'),
               ('markers', config.publish.markers and 'markers'),
               ('jacobians', config.publish.jacobians and 'Jacobians (jacobians/*)'),
               ('aggregate', config.publish.aggregate and 'link_twists_all'),
               ('tf', config.tf.enabled and 'TF (tf)')]
    return [text for _, text in outputs if text]


def run(args, pairs):
    """
    Convert every (input, Target) of ``pairs``; return True when all succeeded.

    Outputs that exist before the run are refused here, once, so that a task
    run again after a worker died knows that what it finds is its own.
    """
    failed = False
    tasks = []
    if any(target.table is not None for _, target in pairs):
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise BagError('tables need pyarrow: pip install pyarrow (in a checkout: pip install '
                           '-r requirements.txt, as make demo does)') from None
    options = argparse.Namespace(**{k: getattr(args, k) for k in (
        'joint_states', 'body_twist', 'storage', 'progress')})
    if args.scheduler is not None:
        options.progress = False   # Dask's bar shows the bags; a worker's stderr is its log
    params = os.path.abspath(args.params)
    for source, target in pairs:
        existing = [path for path in outputs_of(target) if path.exists()]
        if existing:
            print(f'{PROG}: error: {existing[0]} exists already: choose a new output path '
                  '(rosbag2 never overwrites)', file=sys.stderr)
            failed = True
            continue
        # Absolute: a worker's working directory is not ours.
        tasks.append((params, Path(os.path.abspath(source)),
                      Target(*(None if p is None else Path(os.path.abspath(p))
                               for p in target)), options))
    if not tasks:
        return not failed
    many = len(tasks) > 1
    show = args.progress if args.progress is not None else sys.stderr.isatty()
    done = 0
    try:
        if args.scheduler is not None:
            results = corpus.run_dask(tasks, args.scheduler, progress=show and many)
            bar = None
        else:
            bar = tqdm(total=len(tasks), desc='bags', unit='bag', file=sys.stderr,
                       disable=not (show and many), position=len(tasks) if many else None)
            results = corpus.run_local(tasks, args.jobs, progress=lambda: bar.update(1))
        for result in results:
            done += 1
            sys.stdout.write(result.stdout)
            if result.error:
                print(result.error, file=sys.stderr)
                failed = True
        if bar is not None:
            bar.close()
    finally:
        corpus.remove_staging([task[2] for task in tasks])
    if many:
        print(f'{PROG}: {done} of {len(tasks)} bags done, '
              f'{"some failed" if failed else "all written"}')
    return not failed


class BagVerb(cli.Verb):
    """The bag tool's only command."""

    errors = (ClusterError, *ERRORS)

    def add_arguments(self, parser):
        """Add the bags, the params file and the outputs."""
        add_arguments(parser)

    def main(self, args):
        """Convert the bags; 0 when every one was written."""
        pairs, note = jobs_of(args)
        if note is not None:
            print(note)
        config = config_from_file(args.params)
        for source, _ in pairs:
            recorded.check_replay(source, args.params, cli.warning(PROG))
        tables = all(target.table is not None for _, target in pairs)
        skipped = not_written(config, tables)
        if skipped:
            print(f'{PROG}: warning: the params file enables outputs this tool does not write: '
                  f'{", ".join(skipped)}; it writes the twists only'
                  + (' (and the odometry in the tables)' if tables else ''), file=sys.stderr)
        if args.output_dir is not None:
            Path(args.output_dir).mkdir(parents=True, exist_ok=True)
        try:
            ok = run(args, pairs)
        except KeyboardInterrupt:
            print(f'{PROG}: interrupted, no partial output left', file=sys.stderr)
            return 130
        return 0 if ok else 1


main = cli.Tool(PROG, 'Compute the body velocities of every link frame and of the body frame '
                'from bags of joint states (and body twists), as kinematics_node would, and '
                'write them to new bags: INPUT_BAG OUTPUT_BAG, or INPUT_BAG... --output-dir DIR.',
                [BagVerb()])
build_parser = main.build_parser


if __name__ == '__main__':
    sys.exit(main())

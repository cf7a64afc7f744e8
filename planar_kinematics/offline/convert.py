"""
One bag in, its outputs out: the conversion every scheduler of the bag tool runs.

:func:`convert` answers every joint state of a bag as the node would
(:func:`~planar_kinematics.offline.bags.replay_chunks` runs the node's own
per-message :class:`~planar_kinematics.pipeline.runtime.update.Pipeline`) and writes its
bag and/or Parquet table; :func:`run_task` is one bag's task, the same on the
tool's process, a local worker process or a Dask worker (so their outputs are
the same bytes).  Every output is written under a temporary name beside its
final path and renamed when complete (:func:`staged`): a conversion that fails
or is killed leaves no partial bag or table.
"""

from collections import namedtuple
import contextlib
import io
import os
from pathlib import Path
import shutil
import sys
import uuid

from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.offline.bags import (add_connection, BagError, input_connections,
                                            output_topics, reading, replay_chunks, TWIST_STAMPED,
                                            TwistTemplate, writing)
from planar_kinematics.pipeline.config.parameters import config_from_file
from rosbags.rosbag2 import ReaderError, WriterError
from tqdm import tqdm

PARTIAL = '.partial-'
PROG = 'planar_kinematics_bag'
# Below this many input messages the run is too short for a progress bar.
PROGRESS_MIN_MESSAGES = 2000
# A bag's refusals, one line each (a BagError is a PlanarKinematicsError); the rest: run_task.
ERRORS = (PlanarKinematicsError, ReaderError, WriterError, OSError)


Target = namedtuple('Target', ['bag', 'table'])
Target.__doc__ = 'The outputs of one input bag: its bag and its table (Paths, or None).'

Result = namedtuple('Result', ['source', 'stdout', 'error'])
Result.__doc__ = ("One task's outcome: the input bag, its summary text, and its one-line error "
                  'or None.')


def outputs_of(target):
    """Return the output paths of a :class:`Target`."""
    return [path for path in target if path is not None]


@contextlib.contextmanager
def staged(path):
    """
    Give a temporary path beside ``path`` to write into; rename it to ``path`` when done.

    The temporary directory ``.<name>.partial-<random>`` beside ``path`` holds
    the output under its own name, so a bag's files inside are named as they
    will be.  On any exception it is removed and nothing appears at ``path``.

    :raises BagError: when ``path`` appeared meanwhile
    """
    path = Path(path)
    staging = path.parent / f'.{path.name}{PARTIAL}{uuid.uuid4().hex[:12]}'
    staging.mkdir(parents=True)
    try:
        yield staging / path.name
        if path.exists():
            raise BagError(f'{path} exists already: choose a new output path')
        os.rename(staging / path.name, path)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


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


def convert(config, source, target, options, stdout=None, stderr=None, position=None,
            params=None):
    """
    Convert one bag into its bag and/or table; print its summary on ``stdout``.

    Each output is written under a temporary name and renamed when complete
    (:func:`staged`): on any error nothing of
    it is left.

    :param target: :class:`Target` (a path
        may be None), or an output bag path
    :param options: parsed arguments (joint_states, body_twist, storage, progress)
    :param position: line of the progress bar (parallel runs), or None
    :param params: the params file (its text goes into the table), needed with a table
    :return: the number of twists computed
    :raises BagError: for any bag or topic problem, or an output that exists
    """
    stdout = sys.stdout if stdout is None else stdout
    stderr = sys.stderr if stderr is None else stderr
    if not isinstance(target, Target):
        target = Target(Path(target), None)
    _refuse_existing(target)
    topics = output_topics(config)
    counts = {}
    builder = None
    if target.table is not None:
        from planar_kinematics.offline.tables import TableBuilder
        builder = TableBuilder(config, params, source)
    with reading(source) as reader, contextlib.ExitStack() as stack:
        joints, twists = input_connections(reader, config, options.joint_states,
                                           options.body_twist)
        bar = _progress_bar(stack, source, sum(c.msgcount for c in joints + twists), options,
                            stderr, position)
        written = 0
        writer, templates, connections = _open_bag(stack, target, options, topics)
        table = None if builder is None else stack.enter_context(staged(target.table))
        for part in replay_chunks(reader, config, options.joint_states, options.body_twist,
                                  bar.update, counts,
                                  observe=None if builder is None else builder.add):
            if writer is None:
                written += len(part.timestamps)
            else:
                written += write_chunk(writer, templates, connections, part)
        if written == 0:
            # Raised inside the stack: the staged outputs are removed, nothing is renamed.
            reason = next(iter(counts['reasons'].values()), 'the bag has no joint states')
            _summary(config, source, counts, written, topics, stdout)
            raise BagError(f'{source}: no twists computed, nothing written: {reason}')
        if table is not None:
            builder.write(table)
    _summary(config, source, counts, written, topics, stdout)
    for path in outputs_of(target):
        print(f'wrote {path}', file=stdout)
    return written * len(topics)


def _refuse_existing(target):
    """Raise :class:`BagError` when an output of ``target`` exists already."""
    for path in outputs_of(target):
        if path.exists():
            raise BagError(f'{path} exists already: choose a new output path (rosbag2 never '
                           'overwrites)')


def _progress_bar(stack, source, total, options, stderr, position):
    """
    Enter and return the progress bar of one bag of ``total`` messages on ``stderr``.

    It shows when ``options.progress`` says so, or (None) when ``stderr`` is a
    terminal and the bag has at least :data:`PROGRESS_MIN_MESSAGES` messages.
    """
    enabled = options.progress if options.progress is not None else (
        stderr.isatty() and total >= PROGRESS_MIN_MESSAGES)
    return stack.enter_context(tqdm(total=total, desc=source.name, unit='msg', file=stderr,
                                    disable=not enabled, position=position, leave=True,
                                    mininterval=0.2, dynamic_ncols=True))


def _open_bag(stack, target, options, topics):
    """
    Enter the staged output bag of ``target``, with a connection per output topic.

    :return: (writer, templates, connections), or three Nones when ``target``
        has no bag
    """
    if target.bag is None:
        return None, None, None
    staging = stack.enter_context(staged(target.bag))
    writer = stack.enter_context(writing(staging, options.storage))
    templates = [TwistTemplate(topic) for topic in topics]
    connections = [add_connection(writer, topic.topic, TWIST_STAMPED) for topic in topics]
    return writer, templates, connections


def _summary(config, source, counts, written, topics, stdout):
    """Print the summary of one bag: messages in, updates out, what was skipped and why."""
    outcomes = counts['outcomes']
    print(f'{PROG}: {source}: {counts["joint_states"]} joint states'
          + (f', {counts["body_twists"]} body twists' if config.chain.mobile else '')
          + f' -> {written} updates, {written * len(topics)} twists on {len(topics)} topics',
          file=stdout)
    for outcome, reason in counts['reasons'].items():
        print(f'  skipped {outcomes[outcome]} joint state(s): {reason}', file=stdout)


def run_task(params, source, target, options, position=None):
    """
    Convert one bag into its outputs; never raises.

    Runs in the tool's process, a local worker process or a Dask worker, with
    the same arguments and the same code.  Outputs that exist already were
    written by an earlier attempt of this run (the tool refuses outputs that
    exist before it starts), so only the others are written.

    :param params: the params file (a path the worker can read)
    :param target: the :class:`Target` of the bag
    :param options: the parsed options of the tool the conversion needs
    :param position: line of the bag's progress bar, or None
    :return: :class:`Result`
    """
    stdout = io.StringIO()
    try:
        left = Target(*(None if path is None or path.exists() else path for path in target))
        for path in outputs_of(target):
            if path not in outputs_of(left):
                print(f'wrote {path} (by an earlier attempt of this task)', file=stdout)
        if not outputs_of(left):
            return Result(source, stdout.getvalue(), None)
        # The tool has warned about the params file once already.
        config = config_from_file(params, warn=lambda text: None)
        convert(config, source, left, options, stdout=stdout, position=position,
                params=params)
    except ERRORS as error:
        # Every error names its bag, also one raised by a message deep inside it.
        text = str(error) if str(source) in str(error) else f'{source}: {error}'
        return Result(source, stdout.getvalue(), f'{PROG}: error: {text}')
    except Exception as error:   # a bag that breaks the reader in an unforeseen way
        return Result(source, stdout.getvalue(),
                      f'{PROG}: error: {source}: {type(error).__name__}: {error}')
    return Result(source, stdout.getvalue(), None)

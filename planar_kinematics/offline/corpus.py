"""
A corpus of bags: one task per bag, on local processes or on a Dask cluster.

Both schedulers run the same :func:`run_task` (so their outputs are the same
bytes), and every output is written under a temporary name beside its final
path and renamed when complete (:func:`staged`): a task that fails or is
killed leaves no partial bag or table, and :func:`remove_staging` clears what
a killed task left once the run is over.  A task that runs again (Dask
reschedules the tasks of a worker that died) writes only the outputs its
earlier attempt did not finish; the tool checks before the run that none of
them existed.  Dask (``dask.distributed``) is an optional extra: ``pip install
'planar_kinematics[cluster]'``.
"""

from collections import namedtuple
from concurrent.futures import as_completed, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
import contextlib
import io
import multiprocessing
import os
from pathlib import Path
import shutil
import uuid

from planar_kinematics.offline.bags import BagError

EXTRA = 'cluster'
PARTIAL = '.partial-'

Target = namedtuple('Target', ['bag', 'table'])
Target.__doc__ = 'The outputs of one input bag: its bag and its table (Paths, or None).'

Result = namedtuple('Result', ['source', 'stdout', 'error'])
Result.__doc__ = ("One task's outcome: the input bag, its summary text, and its one-line error "
                  'or None.')


class ClusterError(Exception):
    """The cluster cannot be used (Dask missing, scheduler unreachable): one line for the user."""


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


def remove_staging(targets):
    """Remove what killed tasks left beside the outputs of ``targets``; return how many."""
    removed = 0
    for target in targets:
        for path in outputs_of(target):
            for stray in path.parent.glob(f'.{path.name}{PARTIAL}*'):
                shutil.rmtree(stray, ignore_errors=True)
                removed += 1
    return removed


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
    # Imported here: a Dask worker unpickles this function by its module.
    from planar_kinematics.offline import bag_tool
    from planar_kinematics.pipeline.parameters import config_from_file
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
        bag_tool.convert(config, source, left, options, stdout=stdout, position=position,
                         params=params)
    except bag_tool.ERRORS as error:
        # Every error names its bag, also one raised by a message deep inside it.
        text = str(error) if str(source) in str(error) else f'{source}: {error}'
        return Result(source, stdout.getvalue(), f'{bag_tool.PROG}: error: {text}')
    except Exception as error:   # a bag that breaks the reader in an unforeseen way
        return Result(source, stdout.getvalue(),
                      f'{bag_tool.PROG}: error: {source}: {type(error).__name__}: {error}')
    return Result(source, stdout.getvalue(), None)


def run_local(tasks, jobs, progress=None):
    """
    Run ``tasks`` [(params, source, target, options)] on ``jobs`` local processes.

    One job runs them in this process, one after the other.

    :param progress: a callable called once per finished bag, or None
    :return: iterator of :class:`Result`, as they finish
    """
    if jobs == 1 or len(tasks) == 1:
        for task in tasks:
            result = run_task(*task)
            if progress is not None:
                progress()
            yield result
        return
    context = multiprocessing.get_context('spawn')
    with ProcessPoolExecutor(max_workers=min(jobs, len(tasks)), mp_context=context) as pool:
        futures = {pool.submit(run_task, *task, k): task[1] for k, task in enumerate(tasks)}
        for future in as_completed(futures):
            if progress is not None:
                progress()
            try:
                yield future.result()
            except BrokenProcessPool as error:   # a worker process was killed
                yield Result(futures[future], '', f'planar_kinematics_bag: error: '
                             f'{futures[future]}: its worker process died ({error})')


def dask_client(address):
    """
    Return a :class:`distributed.Client` of the scheduler at ``address``.

    :raises ClusterError: when Dask is not installed or the scheduler does not answer
    """
    try:
        from distributed import Client
    except ImportError:
        raise ClusterError(f"--scheduler needs Dask: install the '{EXTRA}' extra (pip install "
                           f"'planar_kinematics[{EXTRA}]', i.e. dask and distributed)") from None
    try:
        return Client(address, timeout='10s')
    except (OSError, TimeoutError, ValueError) as error:
        raise ClusterError(f'--scheduler {address}: no Dask scheduler answers there '
                           f'({type(error).__name__}: {error})') from None


def run_dask(tasks, address, progress=False):
    """
    Run ``tasks`` [(params, source, target, options)] on the Dask cluster at ``address``.

    One task per bag.  A worker that dies takes its tasks with it and the
    scheduler runs them again elsewhere (up to its ``allowed-failures``); a
    bag whose task failed that often is reported with Dask's reason.

    :param progress: show Dask's progress bar (on stdout) while the tasks run
    :return: iterator of :class:`Result`, as they finish
    :raises ClusterError: see :func:`dask_client`
    """
    client = dask_client(address)   # first: it says which extra is missing
    from distributed import as_completed as completed, progress as dask_progress
    try:
        run = uuid.uuid4().hex[:8]
        # pure=False: two runs over the same bag are two tasks.
        futures = {client.submit(run_task, *task, key=f'planar_kinematics_bag-{run}-{k}',
                                 pure=False): task[1] for k, task in enumerate(tasks)}
        if progress:
            dask_progress(list(futures))
        for future in completed(futures):
            source = futures[future]
            try:
                yield future.result()
            except Exception as error:   # KilledWorker, a worker that cannot import us, ...
                yield Result(source, '', f'planar_kinematics_bag: error: {source}: the cluster '
                                         f'failed its task ({type(error).__name__}: {error})')
    finally:
        client.close()

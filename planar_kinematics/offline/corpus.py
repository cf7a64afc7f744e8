"""
A corpus of bags: one task per bag, on local processes or on a Dask cluster.

Both schedulers run the same
:func:`~planar_kinematics.offline.convert.run_task` (so their outputs are the
same bytes), and every output is written under a temporary name beside its
final path and renamed when complete
(:func:`~planar_kinematics.offline.convert.staged`): a task that fails or is
killed leaves no partial bag or table, and :func:`remove_staging` clears what
a killed task left once the run is over.  A task that runs again (Dask
reschedules the tasks of a worker that died) writes only the outputs its
earlier attempt did not finish; the tool checks before the run that none of
them existed.  Dask (``dask.distributed``) is an optional extra: ``pip install
'planar_kinematics[cluster]'``.
"""

from concurrent.futures import as_completed, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
import multiprocessing
import shutil
import uuid

from planar_kinematics.offline.convert import outputs_of, PARTIAL, Result, run_task
from planar_kinematics.offline.errors import OfflineError

EXTRA = 'cluster'


class ClusterError(OfflineError):
    """The cluster cannot be used (Dask missing, scheduler unreachable): one line for the user."""


def remove_staging(targets):
    """Remove what killed tasks left beside the outputs of ``targets``; return how many."""
    removed = 0
    for target in targets:
        for path in outputs_of(target):
            for stray in path.parent.glob(f'.{path.name}{PARTIAL}*'):
                shutil.rmtree(stray, ignore_errors=True)
                removed += 1
    return removed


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
        raise ClusterError(f'--scheduler needs Dask: pip install dask distributed (or install '
                           f"the '{EXTRA}' extra)") from None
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

"""
Busy processes beside a measurement: what ``--load`` means in every benchmark.

A robot computer runs other nodes; the benchmarks' ``--load`` keeps every core
but one busy with a process spinning in a loop (the measured processes share
the remaining core with them), for as long as the ``with`` block lasts.
"""

import contextlib
import multiprocessing
import os


def _spin():
    while True:
        pass


def busy_count():
    """Return the number of busy processes of ``--load``: one per core but one."""
    return max((os.cpu_count() or 1) - 1, 1)


@contextlib.contextmanager
def busy_cores(count):
    """
    Keep ``count`` processes spinning for the duration of the block (0: none).

    :return: a context manager giving ``count``
    """
    context = multiprocessing.get_context('spawn')
    workers = [context.Process(target=_spin, daemon=True) for _ in range(count)]
    for worker in workers:
        worker.start()
    try:
        yield count
    finally:
        for worker in workers:
            worker.terminate()
        for worker in workers:
            worker.join()


def describe(count):
    """Return the words a benchmark prints for its load."""
    return 'idle' if not count else f'loaded: {count} busy process{"es" if count > 1 else ""}'

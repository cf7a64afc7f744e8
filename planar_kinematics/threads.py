"""
Keep the batch path's small matrix products on the calling thread.

numpy hands every matrix product to its BLAS (OpenBLAS in the wheels), which
splits products of a few hundred rows over all cores.  The batch path's
products are small and many; on a machine whose other cores are busy (a
robot computer) the BLAS threads wait for those cores and the batch path
gets about ten times slower (issue 12).  :func:`single_threaded_blas` wraps
the public batch entry points so that their products run on one thread and
restores the caller's BLAS threads afterwards.  A nested call (a batch entry
point calling another) limits once.
"""

import functools
import threading

from threadpoolctl import ThreadpoolController

_state = threading.local()
_controller = []


def _blas():
    """Return the process's ThreadpoolController, built on first use (numpy is loaded then)."""
    if not _controller:
        _controller.append(ThreadpoolController())
    return _controller[0]


def single_threaded_blas(function):
    """
    Return ``function`` running with one BLAS thread (and the old count restored after).

    The limit costs about 10 us per call; the single-configuration path does
    not need it (plain Python, no BLAS).
    """
    @functools.wraps(function)
    def limited(*args, **kwargs):
        if getattr(_state, 'depth', 0):
            return function(*args, **kwargs)
        _state.depth = 1
        try:
            with _blas().limit(limits=1, user_api='blas'):
                return function(*args, **kwargs)
        finally:
            _state.depth = 0
    return limited

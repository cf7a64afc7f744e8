"""
Keep the batch path's small matrix products on the calling thread.

numpy hands every matrix product to its BLAS (OpenBLAS in the wheels), which
splits products of a few hundred rows over all cores.  The batch path's
products are small and many; on a machine whose other cores are busy (a
robot computer) the BLAS threads wait for those cores and the batch path
gets about ten times slower (docs/performance.md).  :func:`single_threaded_blas` wraps
the public batch entry points so that their products run on one thread and
restores the caller's BLAS threads afterwards.  A nested call (a batch entry
point calling another) limits once.
"""

import functools
import threading

import numpy as np
from threadpoolctl import ThreadpoolController

_state = threading.local()
_blas_libraries = []


def _blas():
    """Return threadpoolctl's controllers of the loaded BLAS libraries, found on first use."""
    if not _blas_libraries:
        found = ThreadpoolController().select(user_api='blas').lib_controllers
        _blas_libraries.append(list(found))
    return _blas_libraries[0]


def _one_configuration(args):
    for arg in args:
        if isinstance(arg, np.ndarray):
            return arg.ndim < 2
    return False


def single_threaded_blas(function):
    """
    Return ``function`` running with one BLAS thread (and the old count restored after).

    The limit costs about 5 us per call (threadpoolctl's get and set of the
    library's thread count; its ``limit`` context costs 10 us), so a call whose
    first array argument is one configuration (``ndim < 2``: BLAS does not
    thread that) runs unlimited.  The single-configuration path needs none
    (plain Python, no BLAS).
    """
    @functools.wraps(function)
    def limited(*args, **kwargs):
        if getattr(_state, 'depth', 0) or _one_configuration(args):
            return function(*args, **kwargs)
        libraries = _blas()
        before = [library.get_num_threads() for library in libraries]
        _state.depth = 1
        try:
            for library, threads in zip(libraries, before):
                if threads != 1:
                    library.set_num_threads(1)
            return function(*args, **kwargs)
        finally:
            _state.depth = 0
            for library, threads in zip(libraries, before):
                if threads != 1:
                    library.set_num_threads(threads)
    return limited

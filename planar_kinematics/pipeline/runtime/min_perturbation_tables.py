"""
min_perturbation tables for a process that must go on serving: cache first, compute aside.

:func:`~planar_kinematics.pipeline.config.parameters.build_config` asks for a table
last, after every other check.  Given :func:`cached_only` as its table source
it raises :class:`TableNeeded` instead of computing (up to ~30 s), so that the
caller has a verdict on the parameters at once and can compute the table with
:func:`compute_aside` while its current configuration serves.  Pure Python,
no rclpy.
"""

from concurrent.futures import Future
import threading

from planar_kinematics.locomotion import min_perturbation
from planar_kinematics.pipeline.errors import PipelineError, refused_as_config


class TableNeeded(PipelineError):
    """Raised by :func:`cached_only`: the table is not in the cache and must be computed."""

    def __init__(self, arguments):
        chain, _, _, _, points = arguments
        super().__init__(f'body_frame.type min_perturbation: no cached table for this chain '
                         f'and grid ({points}^{chain.n} nodes)')
        self.arguments = arguments   # those of min_perturbation.load_or_compute
        self.key = min_perturbation.cache_key(*arguments)


def cached_only(chain, drag, start, extent, points, log=None):
    """Return the cached table (a table source for build_config); raise TableNeeded if none."""
    table = min_perturbation.load_cached(chain, drag, start, extent, points)
    if table is None:
        raise TableNeeded((chain, drag, start, extent, points))
    return table


def compute_aside(needed, log=None):
    """
    Compute (and cache) the table of a :class:`TableNeeded` in a daemon thread.

    :param log: called with a line when the table cannot be cached
    :return: a :class:`concurrent.futures.Future` of the table; its exception is
        the :class:`~planar_kinematics.pipeline.errors.ConfigError` of a table that
        is not usable (not finite)
    """
    future = Future()
    load_or_compute = refused_as_config(min_perturbation.load_or_compute)

    def compute():
        try:
            future.set_result(load_or_compute(*needed.arguments, log=log))
        except BaseException as error:   # handed to whoever looks at the future
            future.set_exception(error)

    # A daemon: a process told to stop does not wait up to ~30 s for a table.
    threading.Thread(target=compute, name='min_perturbation', daemon=True).start()
    return future

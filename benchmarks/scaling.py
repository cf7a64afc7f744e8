"""
Measure how the kinematics core's single update scales with the number of links.

For mobile, all-revolute chains of N = 3, 10, 30, 100, 300 links (random
lengths, random r, r_dot and xi_b) it times one single-configuration update
as the node does it, ``BodyFrame.update`` with the ``com_mean`` body frame
(every link's f, g, h body velocity plus xi_beta) and prints, per N, the median time per
update and per link.  A least-squares line t(N) = a + b N is fitted to the
medians and its relative residuals are printed: small residuals and a
per-link cost that does not grow with N show that the update is linear in N.
The last line is ``per-link cost N=300/N=30: <ratio>``; a ratio at or below
about 1 means no worse than linear growth (a fixed per-call overhead makes it
smaller), while quadratic terms would drive it well above 1.

Timings use ``time.perf_counter`` with the garbage collector disabled; every
sample times a block of calls, and the sizes are measured in interleaved
rounds so that a noisy machine affects them alike.

Run it from the package root with the project's environment::

    .venv/bin/python benchmarks/scaling.py            # full run
    .venv/bin/python benchmarks/scaling.py --quick    # smoke test
"""

import argparse
import gc
import pathlib
import statistics
import sys
import time

import numpy as np

import planar_kinematics
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain

SIZES = (3, 10, 30, 100, 300)


def make_update(N, rng):
    """
    Return a zero-argument callable doing one core update on an N-link chain.

    :param N: number of links (mobile, all revolute, random lengths)
    :param rng: numpy random generator
    """
    chain = Chain.from_description([f'link_{i}' for i in range(N)],
                                   rng.uniform(0.5, 1.5, size=N),
                                   [f'joint_{k}' for k in range(N - 1)])
    bf = BodyFrame.from_description(chain, 'com_mean')
    r = rng.uniform(-np.pi, np.pi, size=N - 1)
    r_dot = rng.normal(size=N - 1)
    xi = rng.normal(size=3)
    return lambda: bf.update(r.tolist(), r_dot.tolist(), xi.tolist())


def measure(updates, rounds, samples, calls):
    """
    Return the median seconds per call of each callable.

    Every round takes ``samples`` samples of ``calls`` calls from each callable
    in turn; the median is over all rounds.
    """
    times = [[] for _ in updates]
    clock = time.perf_counter
    for update in updates:                       # warm-up
        for _ in range(calls):
            update()
    gc_was_enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        for _ in range(rounds):
            for update, t in zip(updates, times):
                for _ in range(samples):
                    start = clock()
                    for _ in range(calls):
                        update()
                    t.append((clock() - start) / calls)
    finally:
        if gc_was_enabled:
            gc.enable()
    return [statistics.median(t) for t in times]


def main(argv=None):
    """Run the scaling benchmark; the last line gives the per-link cost ratio."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--quick', action='store_true', help='few repetitions (smoke test)')
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args(argv)
    rounds, samples, calls = (2, 3, 5) if args.quick else (15, 20, 20)
    rng = np.random.default_rng(args.seed)
    updates = [make_update(N, rng) for N in SIZES]
    medians = measure(updates, rounds, samples, calls)
    print(f'numpy {np.__version__}, python {sys.version.split()[0]}; mobile all-revolute '
          f'chains, com_mean body frame; median of {rounds * samples} samples x {calls} calls')
    print(f'core: {pathlib.Path(planar_kinematics.__file__).parent}')
    sizes = np.array(SIZES, dtype=float)
    t = np.array(medians)
    design = np.stack([np.ones_like(sizes), sizes], axis=1)
    (a, b), *_ = np.linalg.lstsq(design, t, rcond=None)
    fit = a + b * sizes
    us = 1e6
    print(f'{"N":>5} {"per update [us]":>16} {"per link [us]":>14} {"fit [us]":>10} '
          f'{"residual":>9}')
    for N, tn, fn in zip(SIZES, t, fit):
        print(f'{N:>5} {tn * us:16.2f} {tn / N * us:14.3f} {fn * us:10.2f} '
              f'{(tn - fn) / tn:+9.1%}')
    print(f'least-squares fit: t(N) = {a * us:.2f} us + {b * us:.4f} us * N')
    per_link = dict(zip(SIZES, t / sizes))
    print(f'per-link cost N=300/N=30: {per_link[300] / per_link[30]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

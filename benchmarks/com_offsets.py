"""
Cost of centre-of-mass offsets in the momentum models : general vs diagonal path.

The same 10-link floating chain twice, its centres of mass at the medial points (the
shared kernel's diagonal path) and off them (T_02, T_12 non-zero: the general path),
timed interleaved, best of each, one BLAS thread, in one run (on a shared machine
compare the ratios, not the absolute times):

1. the per-message ``local_connection_one`` (the node's path);
2. the batched ``local_connection`` for 10^4 shapes;
3. the batched ``metric`` (A and M_r: the kinetic energy, the gait tool's cost).

Run: ``.venv/bin/python benchmarks/com_offsets.py``; ``--quick`` uses tiny sizes.
Last line: ``offsets/diagonal N=10: one <r>; batch M=<M> A <r>; metric <r>``.
"""

import argparse
import time

import numpy as np
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion.connection import physics_of
from threadpoolctl import threadpool_limits


def main():
    """Measure the three ratios and print the summary line."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--shapes', type=int, default=10_000, help='batch: configurations')
    parser.add_argument('--quick', action='store_true', help='tiny sizes (smoke test)')
    args = parser.parse_args()
    shapes, repeats, singles = (256, 2, 200) if args.quick else (args.shapes, 15, 5000)
    N = 10
    chain = Chain.from_description([f'l{i + 1}' for i in range(N)], np.linspace(0.08, 0.12, N),
                                   [f'j{i}' for i in range(N - 1)])
    rng = np.random.default_rng(0)
    offsets = rng.normal(scale=0.02, size=(N, 2))
    connections = {'diagonal': physics_of(chain, 'floating').connection(chain),
                   'offsets': physics_of(chain, 'floating',
                                         com_offsets=offsets.tolist()).connection(chain)}
    r = rng.uniform(-1.0, 1.0, (shapes, chain.n))
    one = r[0].tolist()

    def per_message(connection):
        for _ in range(singles):
            connection.local_connection_one(one)

    work = {(kind, name): (lambda c=connection, f=function: f(c))
            for kind, connection in connections.items()
            for name, function in (('one', per_message),
                                   ('A', lambda c: c.local_connection(r)),
                                   ('metric', lambda c: c.metric(r)))}
    best = dict.fromkeys(work, float('inf'))
    with threadpool_limits(1):
        for _ in range(repeats):
            for key, function in work.items():
                start = time.perf_counter()
                function()
                best[key] = min(best[key], time.perf_counter() - start)
    for kind in connections:
        print(f'{kind}: one {1e6 * best[kind, "one"] / singles:.2f} us, batch A '
              f'{1e6 * best[kind, "A"] / shapes:.2f} us/config, metric '
              f'{1e6 * best[kind, "metric"] / shapes:.2f} us/config', flush=True)
    ratio = {name: best['offsets', name] / best['diagonal', name] for name in ('one', 'A',
                                                                               'metric')}
    print(f'offsets/diagonal N=10: one {ratio["one"]:.2f}; batch M={shapes} A {ratio["A"]:.2f}; '
          f'metric {ratio["metric"]:.2f}')


if __name__ == '__main__':
    main()

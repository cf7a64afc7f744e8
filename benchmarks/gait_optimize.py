"""
Gait optimisation time: a three-link viscous swimmer, 4 harmonics, target < 60 s.

Runs ``optimize`` (planar_kinematics.locomotion.optimize) for both objectives along x
on the three-link swimmer of the tests (equal links, drag ratio 2, centered frame)
and prints, per objective, the wall and CPU time, the SLSQP iterations and the
result; then the cost of one cycle with its gradient against one without, as a
ratio measured in the same run (timings on a shared machine are noisy: compare the
ratio and the margin to the target, not absolute times).

Run: ``.venv/bin/python benchmarks/gait_optimize.py [--harmonics 4]``; ``--quick``
uses one harmonic and one start (the smoke test).  Last line:
``gait optimize 3 links K=<K>: displacement <s> s, efficiency <s> s (target 60 s);
cycle with/without gradient: <r>``.
"""

import argparse
import time

import numpy as np
from planar_kinematics.locomotion import optimize as optimal
from planar_kinematics.pipeline.config.parameters import build_config

TARGET = 60.0
SWIMMER = {
    'chain.link_names': ['link1', 'link2', 'link3'], 'chain.link_lengths': [1.0, 1.0, 1.0],
    'chain.joint_names': ['alpha1', 'alpha2'], 'chain.base_link': 'link2',
    'body_frame.type': 'centered', 'twist.source': 'connection',
    'physics.model': 'viscous', 'physics.drag_ratio': 2.0}


def best_of(function, repeats):
    """Return the shortest wall time of ``repeats`` calls, in seconds."""
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main(argv=None):
    """Run the benchmark; print the figures and the summary line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--harmonics', type=int, default=optimal.DEFAULT_HARMONICS)
    parser.add_argument('--quick', action='store_true', help='one harmonic, one start')
    args = parser.parse_args(argv)
    harmonics, keep = (1, 1) if args.quick else (args.harmonics, 2)   # 2: optimize()'s default
    config = build_config(SWIMMER)
    walls = {}
    for objective in optimal.OBJECTIVES:
        cpu = time.process_time()
        result = optimal.optimize(config, objective, 'x', harmonics, keep=keep)
        cpu = time.process_time() - cpu
        walls[objective] = result.seconds
        d = result.displacement
        print(f'{objective:>12}: wall {result.seconds:6.2f} s, CPU {cpu:6.2f} s, '
              f'{result.iterations} iterations; x = {d[0]:+.5f} m, y = {d[1]:+.5f} m, '
              f'theta = {d[2]:+.5f} rad, cost {result.cost:.5f}, efficiency '
              f'{result.efficiency:.5f}')
    problem = optimal.Problem(config, harmonics)
    p = problem.basis.parameters(result.gait)
    with_gradient = best_of(lambda: problem.cycle(p), 20)
    without = best_of(lambda: problem.cycle(p, gradient=False), 20)
    print(f'one cycle ({optimal.STEPS} steps): {with_gradient * 1e3:.2f} ms with gradient, '
          f'{without * 1e3:.2f} ms without ({problem.basis.size} parameters)')
    print(f'gait optimize 3 links K={harmonics}: displacement {walls["displacement"]:.2f} s, '
          f'efficiency {walls["efficiency"]:.2f} s (target {TARGET:g} s); '
          f'cycle with/without gradient: {with_gradient / without:.2f}')
    return 0 if max(walls.values()) < TARGET or args.quick else 1


if __name__ == '__main__':
    np.seterr(all='ignore')
    raise SystemExit(main())

"""
The pipeline's cost per update (no rclpy): Pipeline.joint_state with every output on.

What it measures, for a mobile N-link snake (default N = 10, random lengths,
a fresh body twist before every JointState): the time of one
``Pipeline.joint_state`` call, the per-message computation the node and the
offline tools share (message filling and publishing are not included), for

- ``twists``: the defaults (medial link twists and the body frame's);
- ``all``: every output on: f, g, h twists of every link, odometry, link poses,
  markers, spatial representation, Jacobians, link_twists_all, TF, propagated
  covariances, the connection and the power;
- ``all, body input``: the same with ``twist.input_frame`` body;
- ``all, connection``: the same with ``twist.source`` connection (xi_b = -A r_dot);
- ``twists, NaN rates``: the defaults fed NaN velocities, as ros2_control sends them
  for position-only joints: every rate estimated (joint_states.velocity_estimator).

Every sample times a block of updates; the configurations' samples are
interleaved in one run and the table gives medians in microseconds per update
and each configuration's ratio to ``twists``.

Run from the package root::

    .venv/bin/python benchmarks/pipeline_cost.py [--links 10] [--samples 31]
"""

import argparse
import gc
import pathlib
import statistics
import sys
import time

import numpy as np

import planar_kinematics
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.schema import EVERY_OUTPUT
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED

ALL = dict(EVERY_OUTPUT, **{'publish.representation': 'spatial'})
CONFIGURATIONS = {
    'twists': {},
    'all': ALL,
    'all, body input': dict(ALL, **{'twist.input_frame': 'body'}),
    'all, connection': dict(ALL, **{'twist.source': 'connection', 'twist.covariance': False}),
    'twists, NaN rates': {},
}
NAN_RATES = ('twists, NaN rates',)   # fed NaN velocities


def snake(N, rng):
    """Return the chain parameters of a mobile N-link snake with random lengths."""
    return {'chain.link_names': [f'link{i + 1}' for i in range(N)],
            'chain.link_lengths': rng.uniform(0.5, 1.5, size=N).tolist(),
            'chain.joint_names': [f'joint{k + 1}' for k in range(N - 1)]}


class Feed:
    """One configuration's pipeline and an endless stream of inputs for it."""

    def __init__(self, values, rng, count=256, nan=False):
        self.config = build_config(values)
        self.pipeline = Pipeline(self.config)
        n = self.config.chain.n
        self.names = list(self.config.chain.joint_names)
        self.r = rng.uniform(-0.8, 0.8, size=(count, n)).tolist()
        self.r_dot = [[float('nan')] * n] * count if nan else rng.normal(size=(count, n)).tolist()
        self.xi = rng.normal(size=(count, 3)).tolist()
        self.covariance = (0.01 * np.eye(6)).ravel().tolist()
        self.k = 0
        self.t = 0.0

    def __call__(self):
        """Send one body twist and one JointState; return the update."""
        k = self.k % len(self.r)
        self.k += 1
        self.t += 1e-3
        self.pipeline.body_twist(self.t, self.xi[k], self.covariance)
        return self.pipeline.joint_state(self.t, self.names, self.r[k], self.r_dot[k])


def main(argv=None):
    """Measure every configuration and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--links', type=int, default=10)
    parser.add_argument('--samples', type=int, default=31)
    parser.add_argument('--calls', type=int, default=200, help='updates per sample')
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    chain = snake(args.links, rng)
    feeds = {label: Feed(dict(chain, **extra), rng, nan=label in NAN_RATES)
             for label, extra in CONFIGURATIONS.items()}
    for label, feed in feeds.items():
        feed()   # estimated rates need a second position
        update = feed()
        if update.outcome != PUBLISHED:
            sys.exit(f'ABORT {label}: the update was not published ({update.reason})')
    times = {label: [] for label in feeds}
    clock = time.perf_counter
    gc.collect()
    gc.disable()
    try:
        for _ in range(args.samples):
            for label, feed in feeds.items():
                start = clock()
                for _ in range(args.calls):
                    feed()
                times[label].append((clock() - start) / args.calls)
    finally:
        gc.enable()
    print(f'core: {pathlib.Path(planar_kinematics.__file__).parent}')
    print(f'N = {args.links}; median of {args.samples} samples x {args.calls} updates, '
          'interleaved; us per Pipeline.joint_state (with its body_twist)')
    base = statistics.median(times['twists'])
    for label, samples in times.items():
        median = statistics.median(samples)
        low, high = np.percentile(samples, [10, 90])
        print(f'{label:18} {median * 1e6:8.1f} us  (p10 {low * 1e6:.1f}, p90 {high * 1e6:.1f})'
              f'  x{median / base:.2f} of twists')
    print(f'pipeline per update N={args.links}: twists {base * 1e6:.1f} us; all '
          f'{statistics.median(times["all"]) * 1e6:.1f} us')
    return 0


if __name__ == '__main__':
    sys.exit(main())

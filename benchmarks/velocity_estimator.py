"""
Accuracy of the estimated joint rates: twists against ground truth.

A fixed three-link arm (revolute joints, lengths 0.4, 0.3, 0.2 m) driven by
known smooth joint trajectories; its encoders give positions quantised to 4096
counts per turn at 100 Hz, sent as ros2_control's joint_state_broadcaster sends
them for position-only hardware: a NaN velocity per joint.  Three pipelines
take each stream: ``joint_states.velocity_estimator`` adaptive_kalman (the
default) and finite_difference on the quantised positions, and the truth
(the exact positions and rates).  The error is every component (m/s, rad/s)
of every published twist (the three medial link frames and the body frame),
RMS over the messages all three answered, from the second one on.

Streams (each joint a sum of three sinusoids with its own phases):

- ``smooth``: 0.3, 0.7, 1.1 Hz, amplitudes 0.8, 0.3, 0.1 rad;
- ``fast``: 3.0, 4.2, 5.1 Hz, amplitudes 0.25, 0.1, 0.05 rad (several Hz);
- ``noisy``: smooth, Gaussian noise of 3 counts before the quantisation;
- ``irregular``: smooth, intervals uniform in 5..15 ms, 5 % of the messages
  dropped, a 0.5 s gap at a third and a time jump back by 5 s at two thirds of
  the stream (the bag loops).

Targets (item 2): adaptive_kalman / finite_difference <= 0.6 on smooth motion
and <= 1.1 on fast motion.  Answered: the share of the adaptive_kalman
pipeline's messages published (the first after a start or a time jump only
starts the estimate).

Run: ``.venv/bin/python benchmarks/velocity_estimator.py [--seconds 20] [--seeds 5]``;
``--quick`` runs 5 s of one seed.  Last line: ``adaptive_kalman/finite_difference
RMS twist error: smooth <r>; fast <r>; noisy <r>; irregular <r>; answered <min %>``.
"""

import argparse
import math
import sys

import numpy as np
from planar_kinematics.core.rate_estimators import COUNTS_PER_TURN
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED

COUNT = 2.0 * math.pi / COUNTS_PER_TURN
RATE = 100.0
ARM = {'chain.link_names': ['link1', 'link2', 'link3'],
       'chain.link_lengths': [0.4, 0.3, 0.2],
       'chain.joint_names': ['j1', 'j2', 'j3'],
       'chain.base': 'fixed'}
MOTIONS = {'smooth': ((0.3, 0.7, 1.1), (0.8, 0.3, 0.1)),
           'fast': ((3.0, 4.2, 5.1), (0.25, 0.1, 0.05))}
STREAMS = ('smooth', 'fast', 'noisy', 'irregular')
ESTIMATORS = ('adaptive_kalman', 'finite_difference')


def stream(kind, seconds, rng, n=3):
    """Return (stamps, motion times, quantised positions, true positions, true rates)."""
    if kind == 'irregular':
        steps = rng.uniform(0.5, 1.5, int(seconds * RATE)) / RATE
        times = np.cumsum(steps)
        times = times[rng.random(times.size) >= 0.05]
        times = times[(times < seconds / 3) | (times > seconds / 3 + 0.5)]   # the gap
    else:
        times = np.arange(int(seconds * RATE)) / RATE
    stamps = times.copy()
    stamps[times > 2 * seconds / 3] -= 5.0                                   # the jump back
    frequencies, amplitudes = MOTIONS['fast' if kind == 'fast' else 'smooth']
    w = 2.0 * math.pi * np.array(frequencies)                                # (3,)
    phases = rng.uniform(-math.pi, math.pi, (n, 3))
    angle = times[:, None, None] * w + phases                                # (T, n, 3)
    r = (np.array(amplitudes) * np.sin(angle)).sum(axis=-1)
    r_dot = (np.array(amplitudes) * w * np.cos(angle)).sum(axis=-1)
    measured = r + (rng.normal(scale=3 * COUNT, size=r.shape) if kind == 'noisy' else 0.0)
    if kind != 'irregular':
        stamps = times
    return stamps, np.round(measured / COUNT) * COUNT, r, r_dot


def twists(update):
    """Return every published twist component of an update, one flat array."""
    return np.concatenate([np.ravel(update.links.g), np.ravel(update.beta)])


def errors(kind, seconds, rng):
    """Return ({estimator: squared errors}, answered fraction of adaptive_kalman) of a stream."""
    stamps, measured, r, r_dot = stream(kind, seconds, rng)
    pipelines = {name: Pipeline(build_config(dict(ARM, **{
        'joint_states.velocity_estimator': name}))) for name in ESTIMATORS}
    truth = Pipeline(build_config(ARM))
    names, nan = ARM['chain.joint_names'], [math.nan] * 3
    squared = {name: [] for name in ESTIMATORS}
    answered = 0
    for t, z, q, q_dot in zip(stamps.tolist(), measured.tolist(), r.tolist(), r_dot.tolist()):
        exact = truth.joint_state(t, names, q, q_dot)
        updates = {name: p.joint_state(t, names, z, nan) for name, p in pipelines.items()}
        answered += updates[ESTIMATORS[0]].outcome == PUBLISHED
        if exact.outcome == PUBLISHED and all(u.outcome == PUBLISHED for u in updates.values()):
            for name, update in updates.items():
                squared[name].append((twists(update) - twists(exact)) ** 2)
    return squared, answered / len(stamps)


def main():
    """Measure each stream and print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--seconds', type=float, default=20.0, help='length of each stream')
    parser.add_argument('--seeds', type=int, default=5, help='streams of each kind')
    parser.add_argument('--quick', action='store_true', help='5 s of one seed (smoke test)')
    args = parser.parse_args()
    seconds, seeds = (5.0, 1) if args.quick else (args.seconds, args.seeds)
    print(f'{seeds} stream(s) of {seconds:g} s per kind, {COUNTS_PER_TURN} counts per turn, '
          f'{RATE:g} Hz, NaN velocities; RMS twist error (m/s and rad/s components)')
    ratios, least = {}, 1.0
    for kind in STREAMS:
        rng = np.random.default_rng([STREAMS.index(kind), 26])
        total = {name: [] for name in ESTIMATORS}
        for _ in range(seeds):
            squared, answered = errors(kind, seconds, rng)
            least = min(least, answered)
            for name in ESTIMATORS:
                total[name] += squared[name]
        rms = {name: math.sqrt(float(np.mean(total[name]))) for name in ESTIMATORS}
        ratios[kind] = rms['adaptive_kalman'] / rms['finite_difference']
        print(f'{kind:10} adaptive_kalman {rms["adaptive_kalman"]:.5f}  finite_difference '
              f'{rms["finite_difference"]:.5f}  ratio {ratios[kind]:.2f}  '
              f'({len(total["adaptive_kalman"])} updates)')
    print('adaptive_kalman/finite_difference RMS twist error: '
          + '; '.join(f'{kind} {ratio:.2f}' for kind, ratio in ratios.items())
          + f'; answered {100.0 * least:.1f}%')
    return 0


if __name__ == '__main__':
    sys.exit(main())

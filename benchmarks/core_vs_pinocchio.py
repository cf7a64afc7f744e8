"""
Benchmark the kinematics core's body-velocity update against pinocchio.

What it measures, on the same mobile, all-revolute chains (N = 3, 10, 30 links
of random lengths, random r, r_dot and xi_b):

(a) single update: every medial frame's body velocity plus xi_beta of the
    ``com_mean`` body frame by the core's single-configuration path
    (``BodyFrame.update(r.tolist(), ..., points=('medial',))``: the one
    propagation into a KinematicState that the pipeline makes per message,
    read out as floats),
    versus pinocchio's ``forwardKinematics(model, data,
    q, v)`` followed by ``getFrameVelocity(model, data, fid, LOCAL)`` for
    every medial frame;
(b) batch: ``body_frame.body_velocities`` once on ``(M, n)`` arrays, M = 10^4, versus a
    Python loop of the same pinocchio calls over the M configurations.

The ratios (core time / pinocchio time) compare that like-for-like work; the
table also gives the core's full update (f, g and h of every link plus
xi_beta, the default ``points``) for reference.

The pinocchio model is a ``JointModelPlanar`` root at the base link's medial
frame g_b with the distal and proximal links hanging off it on
``JointModelRZ`` joints placed at the chain's joints, and an operational frame
at every medial point.  Proximal joints turn the other way in the tree, so
their pinocchio values are -alpha_k.  The pinocchio (q, v) vectors are built
before timing, which only favours pinocchio.  At start-up the script checks
that pinocchio's LOCAL frame velocities equal the core's medial body
velocities to 1e-9 and aborts otherwise.

Timings use ``time.perf_counter`` with the garbage collector disabled; every
sample times a block of calls, the core and pinocchio samples are interleaved
in one run, and the table reports medians over the samples in microseconds per
update.  With ``--load`` every core but one runs a busy process during the
measurement (benchmarks/load.py), as on a robot computer running other nodes.
The last line is
``core/pinocchio single N=10: <ratio>; batch M=1e4 N=10: <ratio> (<load>)``.

Run it from the package root with the project's environment::

    .venv/bin/python benchmarks/core_vs_pinocchio.py            # full run
    .venv/bin/python benchmarks/core_vs_pinocchio.py --load     # beside busy cores
    .venv/bin/python benchmarks/core_vs_pinocchio.py --quick    # smoke test
"""

import argparse
import gc
import pathlib
import statistics
import sys
import time

import numpy as np
import pinocchio as pin

import planar_kinematics
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain, POINTS

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from load import busy_cores, busy_count, describe  # noqa: E402, I100

SIZES = (3, 10, 30)
MEDIAL = ('medial',)
TOLERANCE = 1e-9
SINGLE_TARGET = 2.5
BATCH_TARGET = 0.1


def make_chain(N, rng):
    """
    Return a mobile, all-revolute chain of N links with random lengths.

    :param N: number of links
    :param rng: numpy random generator
    """
    lengths = rng.uniform(0.5, 1.5, size=N)
    return Chain.from_description([f'link_{i}' for i in range(N)], lengths,
                                  [f'joint_{k}' for k in range(N - 1)])


def build_pinocchio(chain):
    """
    Return (model, medial frame ids, joint indices, joint signs) for a mobile chain.

    The root is a planar joint at g_b; joint k of the chain becomes an RZ joint
    at h_k.  Distal of the base its value is alpha_k, proximal of it -alpha_k,
    because there the tree runs from link k + 1 to link k.

    :param chain: a mobile, all-revolute :class:`Chain`
    :return: ``(model, frame_ids, index, sign)``; joint k's pinocchio entries
        are ``q[index[k][0]] = sign[k] * r[k]`` and
        ``v[index[k][1]] = sign[k] * r_dot[k]``
    """
    if not chain.mobile or not np.all(chain.revolute == 1.0):
        raise ValueError('the pinocchio model covers mobile, all-revolute chains only')
    lengths, b = chain.link_lengths, chain.base_link
    model = pin.Model()
    joint_of_link = {}
    medial_offset = {}

    def along(x):
        return pin.SE3(np.eye(3), np.array([x, 0.0, 0.0]))

    joint_of_link[b] = model.addJoint(0, pin.JointModelPlanar(), pin.SE3.Identity(), 'base')
    medial_offset[b] = 0.0
    joint_of_chain_joint = {}
    # Distal: link i's joint frame is f_i; joint i - 1 sits at h_{i-1}.
    for i in range(b + 1, chain.N):
        parent = joint_of_link[i - 1]
        x = 0.5 * lengths[b] if i - 1 == b else lengths[i - 1]
        joint_of_link[i] = model.addJoint(parent, pin.JointModelRZ(), along(x), f'joint_{i - 1}')
        joint_of_chain_joint[i - 1] = (joint_of_link[i], 1.0)
        medial_offset[i] = 0.5 * lengths[i]
    # Proximal: link i's joint frame is h_i, at f_{i+1}, turned by -alpha_i.
    for i in range(b - 1, -1, -1):
        parent = joint_of_link[i + 1]
        x = -0.5 * lengths[b] if i + 1 == b else -lengths[i + 1]
        joint_of_link[i] = model.addJoint(parent, pin.JointModelRZ(), along(x), f'joint_{i}')
        joint_of_chain_joint[i] = (joint_of_link[i], -1.0)
        medial_offset[i] = -0.5 * lengths[i]
    frame_ids = []
    for i in range(chain.N):
        frame = pin.Frame(f'medial_{i}', joint_of_link[i], along(medial_offset[i]),
                          pin.FrameType.OP_FRAME)
        frame_ids.append(model.addFrame(frame, False))
    joints = [model.joints[joint_of_chain_joint[k][0]] for k in range(chain.n)]
    index = np.array([(joint.idx_q, joint.idx_v) for joint in joints], dtype=int).reshape(-1, 2)
    sign = np.array([joint_of_chain_joint[k][1] for k in range(chain.n)])
    return model, frame_ids, index, sign


def pinocchio_state(model, index, sign, r, r_dot, xi):
    """
    Return pinocchio (q, v) arrays ``(..., nq)``, ``(..., nv)`` for core states.

    :param r: joint values ``(..., n)``
    :param r_dot: joint rates ``(..., n)``
    :param xi: body velocity of g_b ``(..., 3)``
    """
    batch = np.shape(r)[:-1]
    q = np.zeros(batch + (model.nq,))
    q[..., 2] = 1.0                      # planar root at identity: (x, y, cos, sin)
    q[..., index[:, 0]] = sign * r
    v = np.zeros(batch + (model.nv,))
    v[..., :3] = xi                      # planar root: body velocity (v_x, v_y, omega)
    v[..., index[:, 1]] = sign * r_dot
    return q, v


def pinocchio_update(model, data, frame_ids, q, v):
    """Return pinocchio's LOCAL velocity of every medial frame: one update."""
    pin.forwardKinematics(model, data, q, v)
    return [pin.getFrameVelocity(model, data, fid, pin.LOCAL) for fid in frame_ids]


def pinocchio_batch(model, data, frame_ids, Q, V):
    """Run the pinocchio update for every row of Q and V (a Python loop)."""
    forward, velocity, local = pin.forwardKinematics, pin.getFrameVelocity, pin.LOCAL
    out = []
    for q, v in zip(Q, V):
        forward(model, data, q, v)
        out.append([velocity(model, data, fid, local) for fid in frame_ids])
    return out


def motion_to_twist(motion):
    """Return (v_x, v_y, omega) of a planar pinocchio Motion, checking it is planar."""
    vector = motion.vector
    if np.max(np.abs(vector[[2, 3, 4]])) > TOLERANCE:
        raise AssertionError(f'pinocchio velocity {vector} is not planar')
    return np.array([vector[0], vector[1], vector[5]])


def single_update(bf, r, r_dot, xi, points=POINTS):
    """One update as the node does it: numpy state to floats, BodyFrame.update."""
    return bf.update(r.tolist(), r_dot.tolist(), xi.tolist(), points=points)


def verify(N, chain, bf, model, frame_ids, index, sign, rng, count=20):
    """
    Check pinocchio's LOCAL medial velocities against the core's; exit on mismatch.

    Also checks that the core's batch call matches its single-update calls and
    that its medial-only call matches its full update.
    """
    data = model.createData()
    r = rng.uniform(-np.pi, np.pi, size=(count, chain.n))
    r_dot = rng.normal(size=(count, chain.n))
    xi = rng.normal(size=(count, 3))
    Q, V = pinocchio_state(model, index, sign, r, r_dot, xi)
    batch_links, batch_beta = body_velocities(bf, r, r_dot, xi, points=MEDIAL)
    batch_g = batch_links.g
    full_links, full_beta = body_velocities(bf, r, r_dot, xi)
    worst = max(np.max(np.abs(full_links.g - batch_g)), np.max(np.abs(full_beta - batch_beta)))
    for m in range(count):
        core_g = np.array(single_update(bf, r[m], r_dot[m], xi[m])[0]['medial'])
        worst = max(worst, np.max(np.abs(body_velocities(bf, r[m], r_dot[m], xi[m])[0].g
                                         - core_g)))
        try:
            pin_g = np.array([motion_to_twist(mo)
                              for mo in pinocchio_update(model, data, frame_ids, Q[m], V[m])])
        except AssertionError as error:
            sys.exit(f'ABORT N={N}: {error}; the pinocchio model does not match the chain.')
        worst = max(worst, np.max(np.abs(pin_g - core_g)), np.max(np.abs(batch_g[m] - core_g)))
    if not worst <= TOLERANCE:
        sys.exit(f'ABORT N={N}: pinocchio LOCAL medial velocities differ from the core by '
                 f'{worst:.3e} > {TOLERANCE:g}; the comparison would not be honest.')
    return worst


def interleaved_medians(functions, samples, calls, per_call=1):
    """
    Return the median time per unit of work of each function, in seconds.

    Each sample times ``calls`` back-to-back calls; samples of the functions
    alternate so slow drifts of a noisy machine hit all of them alike.

    :param functions: zero-argument callables
    :param samples: samples per function
    :param calls: calls per sample
    :param per_call: units of work per call (M for a batch call)
    """
    times = [[] for _ in functions]
    clock = time.perf_counter
    for f in functions:                          # warm-up
        f()
    gc_was_enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        for _ in range(samples):
            for f, t in zip(functions, times):
                start = clock()
                for _ in range(calls):
                    f()
                t.append((clock() - start) / (calls * per_call))
    finally:
        if gc_was_enabled:
            gc.enable()
    return [statistics.median(t) for t in times]


def main(argv=None):
    """Run the benchmark and print the table; the last line gives the N=10 ratios."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--quick', action='store_true',
                        help='few repetitions and M = 200 (smoke test)')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--load', action='store_true',
                        help='measure beside one busy process per core but one')
    args = parser.parse_args(argv)
    with busy_cores(busy_count() if args.load else 0) as load:
        return measure(args, load)


def measure(args, load):
    """Measure with ``load`` busy processes running; print the table and summary."""
    if args.quick:
        M, single_samples, single_calls, batch_samples, verify_count = 200, 5, 20, 3, 3
    else:
        M, single_samples, single_calls, batch_samples, verify_count = 10_000, 301, 50, 11, 20
    rng = np.random.default_rng(args.seed)
    print(f'pinocchio {pin.__version__}, numpy {np.__version__}, python '
          f'{sys.version.split()[0]}; mobile all-revolute chains, com_mean body frame; '
          f'{describe(load)}')
    print(f'core: {pathlib.Path(planar_kinematics.__file__).parent}')
    print(f'single: median of {single_samples} samples x {single_calls} calls; '
          f'batch: M = {M}, median of {batch_samples} samples')
    rows = []
    for N in SIZES:
        chain = make_chain(N, rng)
        bf = BodyFrame.from_description(chain, 'com_mean')
        model, frame_ids, index, sign = build_pinocchio(chain)
        worst = verify(N, chain, bf, model, frame_ids, index, sign, rng, verify_count)
        print(f'N={N}: pinocchio LOCAL medial velocities match the core '
              f'(max |diff| {worst:.1e} <= {TOLERANCE:g})')
        data = model.createData()
        r = rng.uniform(-np.pi, np.pi, size=(M, chain.n))
        r_dot = rng.normal(size=(M, chain.n))
        xi = rng.normal(size=(M, 3))
        Q, V = pinocchio_state(model, index, sign, r, r_dot, xi)
        r1, r_dot1, xi1, q1, v1 = r[0].copy(), r_dot[0].copy(), xi[0].copy(), Q[0], V[0]
        single = interleaved_medians(
            [lambda: single_update(bf, r1, r_dot1, xi1, points=MEDIAL),
             lambda: single_update(bf, r1, r_dot1, xi1),
             lambda: pinocchio_update(model, data, frame_ids, q1, v1)],
            single_samples, single_calls)
        batch = interleaved_medians(
            [lambda: body_velocities(bf, r, r_dot, xi, points=MEDIAL),
             lambda: body_velocities(bf, r, r_dot, xi),
             lambda: pinocchio_batch(model, data, frame_ids, Q, V)],
            batch_samples, 1, per_call=M)
        rows.append((N, single, batch))
        if N == 10:
            # The same batch without the entry point's BLAS limit (numpy's default threads).
            unlimited = interleaved_medians(
                [lambda: body_velocities.__wrapped__(bf, r, r_dot, xi, points=MEDIAL)],
                batch_samples, 1, per_call=M)[0] / batch[2]
    us = 1e6
    print()
    print('times in us per update; ratio = core (g + beta) time / pinocchio time')
    print(f'{"":4} | {"single update":^41} | {"batch, per update":^41}')
    header = f'{"g+beta":>8} {"f,g,h+b":>8} {"pinoc.":>8} {"ratio":>7} {"full/p":>6}'
    print(f'{"N":>4} | {header} | {header}')
    for N, single, batch in rows:
        cells = [f'{c * us:8.3f} {a * us:8.3f} {p * us:8.2f} {c / p:7.3f} {a / p:6.2f}'
                 for c, a, p in (single, batch)]
        print(f'{N:>4} | {cells[0]} | {cells[1]}')
    print('(full/p: the full update, f, g, h of every link + beta, over pinocchio)')
    _, single, batch = next(row for row in rows if row[0] == 10)
    single_ratio, batch_ratio = single[0] / single[2], batch[0] / batch[2]
    print(f"batch N=10 with numpy's default BLAS threads (no limit): {unlimited:.3f} "
          '(core / pinocchio)')
    print(f'targets at N=10: single <= {SINGLE_TARGET:g} '
          f'({"met" if single_ratio <= SINGLE_TARGET else "MISSED"}), '
          f'batch <= {BATCH_TARGET:g} ({"met" if batch_ratio <= BATCH_TARGET else "MISSED"})')
    if args.quick:
        print(f'--quick: M = {M}, few repetitions; the figures are not meaningful')
    print(f'core/pinocchio single N=10: {single_ratio:.2f}; batch M=1e4 N=10: {batch_ratio:.2f} '
          f'({describe(load)})')
    return 0


if __name__ == '__main__':
    sys.exit(main())

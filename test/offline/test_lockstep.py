"""
The bag tool's batch (lockstep) equals the node's single-configuration update to the bit.

The reference is :meth:`BodyFrame.update`, itself held to finite differences,
the notes' examples and pinocchio by the core's tests; here only the bits are
compared: every double of every twist, signed zeros included, on random
chains (mobile and fixed, revolute and prismatic, any base link), every kind
of body frame with and without an offset, both input frames, and inputs
with exact zeros.
"""

import math

import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain, POINTS
from planar_kinematics.offline.lockstep import Lockstep
import pytest


def random_case(rng):
    """Return (body_frame, input_frame) of a random chain and body frame."""
    N = int(rng.integers(1, 13))
    base = 'mobile' if rng.random() < 0.6 else 'fixed'
    n = N - 1 if base == 'mobile' else N
    chain = Chain.from_description(
        [f'l{i}' for i in range(N)], rng.uniform(0.1, 2.0, N), [f'j{k}' for k in range(n)],
        ['revolute' if rng.random() < 0.7 else 'prismatic' for _ in range(n)],
        link_masses=rng.uniform(0.1, 2.0, N), base=base,
        base_link=int(rng.integers(0, N)) if base == 'mobile' else None,
        base_pose=rng.normal(size=3) if base == 'fixed' else (0.0, 0.0, 0.0))
    kind = str(rng.choice(['link', 'centered', 'com_mean']))
    body_frame = BodyFrame.from_description(
        chain, kind, link=int(rng.integers(0, N)) if kind == 'link' else '',
        point=str(rng.choice(POINTS)),
        offset=rng.normal(size=3) if rng.random() < 0.5 else (0.0, 0.0, 0.0))
    return body_frame, str(rng.choice(['base', 'body']))


def inputs(rng, n, M):
    r, r_dot, xi = 3.0 * rng.normal(size=(M, n)), rng.normal(size=(M, n)), rng.normal(size=(M, 3))
    r[:3], r[3:5], r_dot[2:6], xi[4:7] = 0.0, -0.0, 0.0, -0.0
    return r, r_dot, xi


@pytest.mark.parametrize('seed', range(4))
def test_lockstep_equals_the_single_update_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    for _ in range(60):
        body_frame, input_frame = random_case(rng)
        chain = body_frame.chain
        r, r_dot, xi = inputs(rng, chain.n, 12)
        links, beta = Lockstep(body_frame).update(r, r_dot, xi, input_frame, POINTS)
        for m in range(len(r)):
            points, expected = body_frame.update(
                r[m].tolist(), r_dot[m].tolist(),
                xi[m].tolist() if chain.mobile else (0.0, 0.0, 0.0), input_frame, POINTS)
            assert np.array(expected).tobytes() == beta[m].tobytes()
            for point in POINTS:
                assert np.array(points[point]).tobytes() == links[point][m].tobytes(), point


def test_the_table_batch_path_differs_in_the_last_bits():
    # Why the bag tool batches the lockstep and not body_velocities: same twists to
    # ~1e-15, other bits (matrix products sum in another order; tan half-angle headings).
    rng = np.random.default_rng(5)
    chain = Chain.from_description([f'l{i}' for i in range(10)], rng.uniform(0.5, 1.5, 10),
                                   [f'j{k}' for k in range(9)])
    body_frame = BodyFrame.from_description(chain, 'com_mean')
    r, r_dot, xi = inputs(rng, 9, 200)
    table, _ = body_velocities(body_frame, r, r_dot, xi)
    links, _ = Lockstep(body_frame).update(r, r_dot, xi)
    np.testing.assert_allclose(table.g, links['medial'], rtol=0, atol=1e-13)
    assert (table.g != links['medial']).any()


def test_falls_back_to_math_trig_when_numpy_differs(monkeypatch):
    # A numpy whose cos is off by one ulp somewhere: the lockstep must use math's.
    from planar_kinematics.offline import lockstep
    cos, sin = lockstep.libm_trig(cos=lambda x: np.nextafter(np.cos(x), 2.0))
    x = np.array([0.0, -0.0, 0.3, 2.0, 1e5])
    assert cos(x).tobytes() == np.array([math.cos(v) for v in x]).tobytes()
    assert sin(x).tobytes() == np.array([math.sin(v) for v in x]).tobytes()
    assert lockstep.libm_trig()[0] is np.cos   # this build's numpy gives libm's bits
    monkeypatch.setattr(lockstep, '_cos', cos)
    monkeypatch.setattr(lockstep, '_sin', sin)
    rng = np.random.default_rng(9)
    body_frame, _ = random_case(rng)
    r, r_dot, xi = inputs(rng, body_frame.chain.n, 8)
    links, beta = Lockstep(body_frame).update(r, r_dot, xi, 'body', POINTS)
    for m in range(len(r)):
        points, expected = body_frame.update(
            r[m].tolist(), r_dot[m].tolist(),
            xi[m].tolist() if body_frame.chain.mobile else (0.0, 0.0, 0.0), 'body', POINTS)
        assert np.array(expected).tobytes() == beta[m].tobytes()

"""
Every physics model, body frame, the curvature and the gait tools on chains with joints off x.

The same physical chain described twice: with ``chain.joint_origins``
(l_k cos phi_k, l_k sin phi_k, theta_k), a segment turns from the one before it
by r_k + theta_k - phi_k + phi_{k+1} (phi of the last link 0; a fixed chain's
first joint adds phi_0), so the seeds' chain of the same lengths at r + that
offset has the same medial frames.  Everything physical (the local connection of
every model, its metric, beta and xi_beta of the kinds that live on the medial
frames, the curvature, a swim) must agree, and the proximal frames differ by
the constant turn phi_k.  The offsets are written here from the definitions,
not read from the code.  The bent chain's connection is also held to finite
differences of itself through the curvature module's analytic derivative, and
every model's fast paths to its readable formulation with slides at angles.
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import inertial, viscous, wheeled
from planar_kinematics.locomotion.connection import physics_of
from planar_kinematics.locomotion.curvature import constraint_curvature
from planar_kinematics.locomotion.gait import ellipse
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import build_config
import pytest

MODELS = [('viscous', 'com_mean'), ('viscous', 'principal_axes'), ('floating', 'com_mean'),
          ('perfect_fluid', 'link'), ('wheeled', 'com_mean')]


def descriptions(model, kind, seed, base='mobile', N=4):
    """Return (bent values, seeds values, offset (n,), phi (N,)) of one physical chain."""
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.4, 1.2, N)
    phi = np.append(rng.uniform(-math.pi, math.pi, N - 1), 0.0)
    theta = rng.uniform(-math.pi, math.pi, N - 1)
    origins = np.stack([lengths[:-1] * np.cos(phi[:-1]), lengths[:-1] * np.sin(phi[:-1]),
                        theta], axis=-1)
    # The turns between segments, modulo 2 pi into (-pi, pi] as the chain takes them
    # (com_mean averages the cumulative angles, so the multiple of 2 pi matters).
    offset = theta - phi[:-1] + phi[1:]
    offset -= 2.0 * math.pi * np.ceil((offset - math.pi) / (2.0 * math.pi))
    n = N - 1 if base == 'mobile' else N
    if base == 'fixed':
        offset = np.append(phi[0], offset)
    seeds = {
        'chain.link_names': [f'l{i}' for i in range(N)], 'chain.link_lengths': list(lengths),
        'chain.joint_names': [f'j{k}' for k in range(n)],
        'chain.link_masses': rng.uniform(0.5, 2.0, N).tolist(),
        'chain.base': base, 'body_frame.type': kind, 'body_frame.link': 'l2',
        'body_frame.point': 'distal'}
    if base == 'mobile':
        seeds.update({'chain.base_link': 'l1', 'twist.source': 'connection',
                      'physics.model': model})
        if model == 'wheeled':
            seeds['physics.wheels'] = ['l0', 'l1', 'l3']
    else:
        seeds['chain.base_pose'] = [0.3, -0.2, 0.9]
    bent = {**seeds, 'chain.joint_origins': origins.ravel().tolist(),
            'chain.link_lengths': [float(lengths[-1])]}
    return bent, seeds, offset, phi


@pytest.mark.parametrize('model, kind', MODELS)
def test_every_model_agrees_with_the_same_chain_on_the_x_axes(model, kind):
    bent_values, seeds_values, offset, _ = descriptions(model, kind, 7)
    bent, seeds = build_config(bent_values), build_config(seeds_values)
    rng = np.random.default_rng(1)
    r = rng.uniform(-0.6, 0.6, (5, bent.chain.n))
    r_dot = rng.normal(size=r.shape)
    fast_b = bent.physics.model.connection(bent.chain)
    fast_s = seeds.physics.model.connection(seeds.chain)
    A = fast_b.local_connection(r)
    np.testing.assert_allclose(A, fast_s.local_connection(r + offset), atol=1e-10)
    for k in range(len(r)):
        np.testing.assert_allclose(fast_b.local_connection_one(r[k].tolist()), A[k],
                                   atol=1e-10)
    np.testing.assert_allclose(fast_b.in_body_frame(bent.body_frame.frame, r),
                               fast_s.in_body_frame(seeds.body_frame.frame, r + offset),
                               atol=1e-10)
    if model != 'wheeled':
        for a, b in zip(fast_b.metric(r), fast_s.metric(r + offset)):
            np.testing.assert_allclose(a, b, atol=1e-10)
        for a, b in zip(constraint_curvature(bent, r), constraint_curvature(seeds, r + offset)):
            np.testing.assert_allclose(a, b, atol=1e-9)
    # And the state of a message: the node's twist.source connection path.
    for k in range(len(r)):
        state_b = bent.body_frame.frame.state(r[k].tolist(), r_dot[k].tolist())
        state_s = seeds.body_frame.frame.state((r[k] + offset).tolist(), r_dot[k].tolist())
        for got, want in zip(fast_b.local_connection_one(state_b),
                             fast_s.local_connection_one(state_s)):
            np.testing.assert_allclose(got, want, atol=1e-10)


@pytest.mark.parametrize('base', ['mobile', 'fixed'])
def test_frames_and_beta_agree_and_the_proximal_frames_turn_by_phi(base):
    bent_values, seeds_values, offset, phi = descriptions('viscous', 'com_mean', 3, base)
    bent, seeds = build_config(bent_values), build_config(seeds_values)
    rng = np.random.default_rng(2)
    r = rng.uniform(-2.0, 2.0, (6, bent.chain.n))
    r_dot = rng.normal(size=r.shape)
    xi = rng.normal(size=(6, 3))
    frames_b, frames_s = bent.chain.forward_kinematics(r), seeds.chain.forward_kinematics(
        r + offset)
    np.testing.assert_allclose(frames_b.g, frames_s.g, atol=1e-12)
    np.testing.assert_allclose(frames_b.h, frames_s.h, atol=1e-12)
    np.testing.assert_allclose(frames_b.f, se2.compose(frames_s.f, np.stack(
        [0.0 * phi, 0.0 * phi, -phi], axis=-1)), atol=1e-12)
    (links_b, beta_b), (links_s, beta_s) = (body_velocities(bent.body_frame.frame, r, r_dot, xi),
                                            body_velocities(seeds.body_frame.frame, r + offset,
                                                            r_dot, xi))
    np.testing.assert_allclose(beta_b, beta_s, atol=1e-12)
    np.testing.assert_allclose(bent.body_frame.frame.beta(r),
                               seeds.body_frame.frame.beta(r + offset),
                               atol=1e-12)
    np.testing.assert_allclose(links_b.g, links_s.g, atol=1e-12)
    np.testing.assert_allclose(links_b.h, links_s.h, atol=1e-12)
    # f_i = f_i(seeds) (0, 0, -phi_i): the body velocity turned by +phi_i.
    c, s = np.cos(phi), np.sin(phi)
    v_x, v_y = links_s.f[..., 0], links_s.f[..., 1]
    np.testing.assert_allclose(links_b.f, np.stack([c * v_x - s * v_y, s * v_x + c * v_y,
                                                    links_s.f[..., 2]], axis=-1), atol=1e-12)


def test_the_bent_connection_derivative_is_its_finite_difference():
    bent = build_config(descriptions('viscous', 'com_mean', 11, N=5)[0])
    fast = bent.physics.model.connection(bent.chain)
    r = np.random.default_rng(4).uniform(-1.0, 1.0, (3, bent.chain.n))
    A, dA = fast.derivative(r)[:2]
    np.testing.assert_allclose(A, fast.local_connection(r), atol=1e-13)
    H = 1e-6
    for j in range(bent.chain.n):
        e = np.zeros(bent.chain.n)
        e[j] = H
        expected = (fast.local_connection(r + e) - fast.local_connection(r - e)) / (2 * H)
        np.testing.assert_allclose(dA[..., j, :, :], expected,
                                   atol=1e-8 * np.abs(expected).max())


def test_a_gait_swims_the_same_on_both_descriptions():
    bent_values, seeds_values, offset, _ = descriptions('viscous', 'com_mean', 5)
    bent, seeds = build_config(bent_values), build_config(seeds_values)
    run_b = swim(bent, ellipse(bent.chain.n, axes=(0.6, 0.4)), cycles=2)
    run_s = swim(seeds, ellipse(seeds.chain.n, axes=(0.6, 0.4), center=offset.tolist()),
                 cycles=2)
    np.testing.assert_allclose(run_b.displacements, run_s.displacements, atol=1e-10)
    np.testing.assert_allclose(run_b.beta, run_s.beta, atol=1e-10)
    np.testing.assert_allclose(run_b.links, run_s.links, atol=1e-10)
    assert np.max(np.abs(run_b.displacements)) > 1e-3


def test_joint_origins_parameter_is_checked_in_one_line():
    bent_values = descriptions('viscous', 'com_mean', 5)[0]
    with pytest.raises(ValueError, match=r'^chain.joint_origins has shape \(8,\): a chain of 4 '
                       r'links needs 3 poses \(x, y, theta\), 9 numbers$'):
        build_config({**bent_values, 'chain.joint_origins': [0.1] * 8})
    origins = list(bent_values['chain.joint_origins'])
    lengths = [math.hypot(*origins[3 * i:3 * i + 2]) for i in range(3)] + [0.5]
    lengths[1] += 1e-6
    with pytest.raises(ValueError, match=r'^chain.link_lengths\[1\] = .* but '
                       r'chain.joint_origins\[3:6\] puts the next joint at'):
        build_config({**bent_values, 'chain.link_lengths': lengths})
    origins[3:5] = [0.0, 0.0]        # two joints at one point: a link of length 0
    assert build_config({**bent_values, 'chain.joint_origins': origins}).chain.link_lengths[
        1] == 0.0
    with pytest.raises(ValueError, match=r'^chain.joint_origins\[4\] = nan: must be finite$'):
        nan = origins[:4] + [math.nan] + origins[5:]
        build_config({**bent_values, 'chain.joint_origins': nan})
    with pytest.raises(ValueError, match=r'^chain.link_lengths\[0\] = 5.0 but '
                       r'chain.joint_origins\[0:3\] puts the next joint at'):
        build_config({**bent_values, 'chain.link_lengths': [5.0, 1.0, 1.0, 1.0]})


READABLE = {'viscous': lambda chain, physics, r: viscous.local_connection(chain, physics, r),
            'floating': lambda chain, physics, r: inertial.local_connection(chain, physics, r),
            'perfect_fluid': lambda chain, physics, r: inertial.local_connection(chain, physics,
                                                                                 r),
            'wheeled': lambda chain, physics, r: wheeled.local_connection(chain, physics, r)}


@pytest.mark.parametrize('model', sorted(READABLE))
@pytest.mark.parametrize('seed', [1, 2, 3])
def test_fast_connections_equal_the_readable_ones_with_slides_at_angles(model, seed):
    # Joints off x and prismatic joints sliding at angles: the fast batch and
    # one-configuration paths against each model's readable formulation (chain.jacobians).
    rng = np.random.default_rng(seed)
    N = 5
    origins = np.stack([rng.uniform(-1, 1, N - 1), rng.uniform(-1, 1, N - 1),
                        rng.uniform(-3, 3, N - 1)], axis=-1)
    types = ['prismatic' if k % 2 == seed % 2 else 'revolute' for k in range(N - 1)]
    chain = Chain.from_description(
        [f'l{i}' for i in range(N)], [0.7], [f'j{k}' for k in range(N - 1)], types,
        link_masses=rng.uniform(0.5, 2.0, N), base_link=2, joint_origins=origins,
        prismatic_angles=rng.uniform(-3, 3, N - 1))
    physics = physics_of(chain, model, wheels=['l0', 'l2', 'l4'])
    fast = physics.connection(chain)
    r = np.where(np.array(types) == 'revolute', rng.uniform(-1, 1, (4, N - 1)),
                 rng.uniform(-0.3, 0.3, (4, N - 1)))
    expected = READABLE[model](chain, physics, r)
    scale = 1.0 + np.abs(expected).max()
    np.testing.assert_allclose(fast.local_connection(r), expected, atol=1e-10 * scale)
    body_frame = BodyFrame.from_description(chain, 'com_mean')
    for k in range(len(r)):
        np.testing.assert_allclose(fast.local_connection_one(r[k].tolist()), expected[k],
                                   atol=1e-10 * scale)
        state = body_frame.state(r[k].tolist(), [0.0] * chain.n)
        np.testing.assert_allclose(fast.local_connection_one(state), expected[k],
                                   atol=1e-10 * scale)
        if model != 'wheeled':
            np.testing.assert_allclose(fast.local_connection(state), expected[k],
                                       atol=1e-10 * scale)
            for a, b in zip(fast.metric(state), fast.metric(r[k])):
                np.testing.assert_allclose(a, b, atol=1e-10 * scale)

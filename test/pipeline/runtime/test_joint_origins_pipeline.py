"""
The per-message pipeline on a chain with ``chain.joint_origins``, every output on.

The same physical snake described twice: on the links' x axes and with its
joints anywhere in the plane (origins (l cos phi, l sin phi, theta)); the bent
description's joint values are the straight one's minus the constant turns
theta_k - phi_k + phi_{k+1}, written here from the definitions.  Each message's
medial and distal twists, beta, the poses in beta, the world outputs, the
connection, the power and the covariances agree; the proximal frames (the joints'
frames) are turned by phi_k, in their twists and poses.  The bent pipeline's
twists also equal the readable formulation's Jacobians times the rates.
"""

import math

import numpy as np
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.schema import EVERY_OUTPUT
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest

N = 5
LENGTHS = np.array([0.5, 0.75, 0.4, 0.9, 0.6])
PHI = np.array([0.4, -1.2, 2.5, 0.3, 0.0])          # the last link lies along its x
THETA = np.array([0.9, -0.4, 1.7, -2.2])
OFFSET = THETA - PHI[:-1] + PHI[1:]
# The turns between segments, as the chain takes them: modulo 2 pi into (-pi, pi].
OFFSET -= 2.0 * np.pi * np.ceil((OFFSET - np.pi) / (2.0 * np.pi))
STRAIGHT = {
    'chain.link_names': [f'l{i}' for i in range(N)],
    'chain.link_lengths': LENGTHS.tolist(),
    'chain.joint_names': [f'j{k}' for k in range(N - 1)],
    'chain.base_link': 'l2',
    **EVERY_OUTPUT,
}
BENT = {**STRAIGHT, 'chain.link_lengths': [float(LENGTHS[-1])],
        'chain.joint_origins': np.stack([LENGTHS[:-1] * np.cos(PHI[:-1]),
                                         LENGTHS[:-1] * np.sin(PHI[:-1]), THETA],
                                        axis=-1).ravel().tolist()}


def turned(rows, angles):
    """Return twists (v_x, v_y, omega) with v turned by the angles."""
    rows = np.asarray(rows)
    c, s = np.cos(angles), np.sin(angles)
    return np.stack([c * rows[:, 0] - s * rows[:, 1], s * rows[:, 0] + c * rows[:, 1],
                     rows[:, 2]], axis=-1)


@pytest.mark.parametrize('extra', [{}, {'twist.source': 'connection', 'twist.covariance': False},
                                   {'body_frame.type': 'principal_axes'},
                                   {'body_frame.type': 'link', 'body_frame.link': 'l3',
                                    'body_frame.point': 'distal', 'twist.input_frame': 'body'}],
                         ids=['com_mean', 'connection', 'principal_axes', 'link_body_input'])
def test_every_output_of_a_bent_chain_is_the_straight_chains(extra):
    bent, straight = build_config({**BENT, **extra}), build_config({**STRAIGHT, **extra})
    pipelines = Pipeline(bent), Pipeline(straight)
    rng = np.random.default_rng(8)
    names = list(bent.chain.joint_names)
    covariance = (0.01 * np.eye(6)).ravel().tolist()
    for k in range(4):
        t = 1.0 + 0.01 * k
        xi = rng.normal(size=3).tolist()
        r, r_dot = rng.uniform(-0.8, 0.8, 4), rng.normal(size=4)
        updates = []
        for pipeline, q in zip(pipelines, (r - OFFSET, r)):
            assert pipeline.body_twist(t, xi, covariance) is None
            updates.append(pipeline.joint_state(t, names, q.tolist(), r_dot.tolist()))
        a, b = updates
        assert a.outcome == b.outcome == PUBLISHED, (a.reason, b.reason)
        np.testing.assert_allclose(a.links.g, b.links.g, atol=1e-12)
        np.testing.assert_allclose(a.links.h, b.links.h, atol=1e-12)
        np.testing.assert_allclose(a.links.f, turned(b.links.f, PHI), atol=1e-12)
        np.testing.assert_allclose(a.beta, b.beta, atol=1e-12)
        np.testing.assert_allclose(np.array(a.poses.g), np.array(b.poses.g), atol=1e-12)
        f_a, f_b = np.array(a.poses.f), np.array(b.poses.f)
        np.testing.assert_allclose(f_a[:, :2], f_b[:, :2], atol=1e-12)
        np.testing.assert_allclose(f_a[:, 2], f_b[:, 2] - PHI, atol=1e-12)
        if a.connection is not None:
            np.testing.assert_allclose(a.connection, b.connection, atol=1e-12)
        np.testing.assert_allclose(a.power, b.power, atol=1e-12)
        if a.covariances is not None:
            np.testing.assert_allclose(a.covariances.sigma_links.g, b.covariances.sigma_links.g,
                                       atol=1e-12)
            np.testing.assert_allclose(a.covariances.sigma_beta, b.covariances.sigma_beta,
                                       atol=1e-12)
        if k and a.world is not None:
            np.testing.assert_allclose(a.world.pose, b.world.pose, atol=1e-12)
        if extra or not k:
            continue
        # The bent twists against the readable formulation (r_dot and xi_b as published).
        J = bent.chain.jacobians(r - OFFSET)
        rates = np.concatenate([xi, r_dot])
        for name, twists in zip('fgh', a.links):
            np.testing.assert_allclose(twists, J._asdict()[name] @ rates, atol=1e-12,
                                       err_msg=name)


def test_a_bent_chain_is_not_the_straight_one():
    # The identity above is not vacuous: at equal joint values the chains differ.
    bent, straight = build_config(BENT), build_config(STRAIGHT)
    r = np.zeros(4)
    assert np.max(np.abs(bent.chain.forward_kinematics(r).g
                         - straight.chain.forward_kinematics(r).g)) > 0.1
    assert math.isclose(bent.chain.link_lengths[1], LENGTHS[1], abs_tol=1e-15)

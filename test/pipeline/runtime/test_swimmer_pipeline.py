"""
twist.source connection, physics.*, publish.connection/power in the shared pipeline (no rclpy).

Expected values from the readable model (planar_kinematics.locomotion.connection's named
functions, checked against an RFT quadrature in test_connection.py) and the
core's body velocities; the connection in beta, which the pipeline computes with
``connection_in_body_frame``, by finite differences of beta's world pose
(support.oracles); the pipeline must hand exactly those to the node.
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.locomotion.connection import Drag, local_connection, power_metric
from planar_kinematics.pipeline.config import schema
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import (NON_FINITE, OUTSIDE_GRID, Pipeline,
                                                       PUBLISHED, STALE)
import pytest
from support import chains
from support.oracles import fd_connection_in_body_frame

SWIMMER = dict(chains.SWIMMER, **{
    'physics.drag_coefficient': 2.5,
    'physics.drag_ratio': 3.0,
    'publish.frames': ['proximal', 'medial', 'distal'],
})
NAMES = SWIMMER['chain.joint_names']


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


def _run(params, samples):
    pipeline = Pipeline(build_config(params))
    return pipeline, [pipeline.joint_state(t, NAMES, r, r_dot) for t, r, r_dot in samples]


@pytest.mark.parametrize('extra', [
    {},
    {'body_frame.type': 'centered', 'body_frame.offset': [0.05, 0.0, 0.2]},
    {'body_frame.type': 'link', 'body_frame.link': 'head', 'body_frame.point': 'distal'},
    {'twist.input_frame': 'body', 'physics.drag_ratio': [2.0, 5.0, 2.0]},
])
def test_connection_source_gives_the_model_twists_without_body_twist(extra):
    params = dict(SWIMMER, **extra, **{'publish.connection': True, 'publish.power': True})
    config = build_config(params)
    chain, bf = config.chain, config.body_frame.frame
    drag = Drag.from_description(chain, params['physics.drag_coefficient'],
                                 params['physics.drag_ratio'])
    r, r_dot = np.array([0.4, -0.7]), np.array([0.9, 0.3])
    _, (update,) = _run(params, [(1.0, r, r_dot)])
    assert update.outcome == PUBLISHED
    A = local_connection(chain, drag, r)
    xi_b = -A @ r_dot
    expected = chain.body_velocities(r, r_dot, xi_b)
    for got, want in zip(update.links, expected):
        np.testing.assert_allclose(got, want, atol=1e-12)
    np.testing.assert_allclose(update.beta, bf.xi_beta(r, r_dot, xi_b), atol=1e-12)
    A_beta = fd_connection_in_body_frame(bf, r, A)
    np.testing.assert_allclose(update.connection, A_beta, atol=1e-12)
    np.testing.assert_allclose(update.beta, -A_beta @ r_dot, atol=1e-12)
    assert update.power == pytest.approx(r_dot @ power_metric(chain, drag, r) @ r_dot,
                                         rel=1e-12)
    # input_frame is irrelevant here: the twist comes from the shape, in g_b.


def test_odometry_integrates_the_connection_twist():
    params = dict(SWIMMER, **{'odometry.enabled': True})
    config = build_config(params)
    drag = Drag.from_description(config.chain, 2.5, 3.0)
    samples = [(1.0, [0.4, -0.7], [0.9, 0.3]), (1.25, [0.5, -0.6], [0.8, 0.4])]
    _, updates = _run(params, samples)
    assert [u.outcome for u in updates] == [PUBLISHED, PUBLISHED]
    r, r_dot = np.array(samples[0][1]), np.array(samples[0][2])
    xi_beta = -fd_connection_in_body_frame(config.body_frame.frame, r,
                                           local_connection(config.chain, drag, r)) @ r_dot
    # The odometry holds the first xi_beta over the interval: the exact exponential.
    np.testing.assert_allclose(updates[1].world.pose, se2.exp(0.25 * xi_beta), atol=1e-12)
    assert np.linalg.norm(updates[1].world.pose[:2]) > 1e-3


def test_topic_source_still_needs_body_twist_and_publishes_the_connection():
    params = dict(SWIMMER, **{'twist.source': 'topic', 'publish.connection': True})
    pipeline = Pipeline(build_config(params))
    assert pipeline.joint_state(1.0, NAMES, [0.1, 0.2], [0.0, 0.0]).outcome == STALE
    pipeline.body_twist(1.0, (0.1, 0.0, 0.0))
    update = pipeline.joint_state(1.0, NAMES, [0.1, 0.2], [0.0, 0.0])
    assert update.outcome == PUBLISHED and update.connection.shape == (3, 2)
    assert update.power is None


def test_a_non_finite_power_drops_the_update_whole(monkeypatch):
    # The twists stay finite (A does not depend on c), only the power overflows.  The
    # parameters refuse a c beyond 1e100; lift that bound to reach the pipeline's check.
    monkeypatch.setattr(schema, 'MAX_MAGNITUDE', math.inf)
    params = dict(SWIMMER, **{'publish.power': True, 'odometry.enabled': True,
                              'physics.drag_coefficient': 1e300})
    pipeline, (first, bad, after) = _run(params, [
        (1.0, [0.1, 0.2], [0.1, 0.1]), (1.1, [0.1, 0.2], [1e10, 1e10]),
        (1.2, [0.1, 0.2], [0.1, 0.1])])
    assert first.outcome == PUBLISHED and after.outcome == PUBLISHED
    assert bad.outcome == NON_FINITE and 'power' in bad.reason
    assert bad.links is None and bad.power is None
    # Rolled back: the odometry integrated the first sample's twist up to the third.
    np.testing.assert_allclose(after.world.pose, se2.exp(0.2 * np.array(first.beta)), atol=1e-12)


def test_min_perturbation_frame_refuses_shapes_off_its_grid():
    params = dict(SWIMMER, **{'body_frame.type': 'min_perturbation',
                              'body_frame.min_perturbation.range': 0.5,
                              'body_frame.min_perturbation.points': 11,
                              'publish.connection': True})
    pipeline, (inside, outside, again) = _run(params, [
        (1.0, [0.2, -0.3], [0.5, 0.5]), (1.1, [0.6, -0.3], [0.5, 0.5]),
        (1.2, [0.3, -0.2], [0.5, 0.5])])
    assert inside.outcome == PUBLISHED and again.outcome == PUBLISHED
    assert outside.outcome == OUTSIDE_GRID
    assert 'outside the min_perturbation grid (+-0.5' in outside.reason
    # Its connection is the tabulated frame's, smaller than com_mean's near the middle.
    com_mean = Pipeline(build_config(dict(params, **{'body_frame.type': 'com_mean'})))
    reference = com_mean.joint_state(1.0, NAMES, [0.2, -0.3], [0.5, 0.5])
    assert abs(inside.connection[2]).sum() < 0.2 * abs(reference.connection[2]).sum()


@pytest.mark.parametrize('params, message', [
    ({'twist.source': 'wind'}, 'twist.source = .wind.: must be one of topic, connection'),
    ({'physics.model': 'inviscid'}, 'physics.model = .inviscid.: must be one of viscous'),
    ({'physics.drag_coefficient': -1.0}, r'physics.drag_coefficient = -1.0: must be positive'),
    ({'physics.drag_ratio': [2.0, 2.0]}, 'physics.drag_ratio has 2 values'),
    ({'physics.drag_ratio': 'big'}, "physics.drag_ratio = 'big': expected a number"),
    ({'body_frame.type': 'min_perturbation', 'body_frame.min_perturbation.points': 2},
     'body_frame.min_perturbation.points = 2: must be an integer >= 3'),
    ({'body_frame.type': 'min_perturbation', 'body_frame.min_perturbation.from': 'link'},
     'body_frame.min_perturbation.from'),
])
def test_swimmer_parameters_are_checked(params, message):
    with pytest.raises(ValueError, match=message):
        build_config(dict(SWIMMER, **params))


@pytest.mark.parametrize('name, value', [('twist.source', 'connection'),
                                         ('publish.connection', True),
                                         ('publish.power', True)])
def test_fixed_chains_refuse_the_connection(name, value):
    arm = {'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1.0, 1.0],
           'chain.joint_names': ['j1', 'j2'], 'chain.base': 'fixed', name: value}
    with pytest.raises(ValueError, match=f'{name} = .*needs chain.base mobile'):
        build_config(arm)

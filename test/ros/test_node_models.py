"""
kinematics_node with the floating, perfect_fluid and wheeled models: energy, singular shapes.

In-process, as test_node_connection.py.  The numbers come from the readable models
(planar_kinematics.locomotion.inertial and .wheeled, which test/locomotion/test_models.py
holds to pinocchio's CRBA and to sympy's closed form).
"""

import numpy as np
from planar_kinematics.locomotion import inertial, wheeled
from planar_kinematics.locomotion.connection import connection_in_body_frame
from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from std_msgs.msg import Float64, Float64MultiArray
from support.chains import UNEQUAL_SWIMMER
from support.harness import spin_until, stamp_msg

pytestmark = pytest.mark.ros

CHAIN = dict(UNEQUAL_SWIMMER, **{'publish.connection': True})


@pytest.mark.parametrize('model, extra', [
    ('floating', {'chain.link_masses': [1.0, 2.0, 1.5], 'chain.link_inertias': [0.05, 0.2, 0.08]}),
    ('perfect_fluid', {'physics.fluid_density': 4.0, 'physics.link_aspect_ratio': 0.2}),
])
def test_inertial_models_publish_their_connection_and_kinetic_energy(graph_of, model, extra):
    params = dict(CHAIN, **extra, **{'physics.model': model, 'publish.kinetic_energy': True})
    graph = graph_of(params, ['body_frame/twist'],
                     subscribe={'connection': Float64MultiArray, 'kinetic_energy': Float64})
    probe, executor = graph.probe, graph.executor
    got = {topic: graph.messages[topic] for topic in ('connection', 'kinetic_energy')}
    r, r_dot = np.array([0.4, -0.7]), np.array([0.9, 0.3])
    probe.send_joints(CHAIN['chain.joint_names'], r, r_dot, stamp_msg(2.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'] and all(
        got.values()))
    config = build_config(params)
    A = inertial.local_connection(config.chain, config.physics.model, r)
    A_beta = connection_in_body_frame(config.body_frame.frame, r, A)
    np.testing.assert_allclose(np.reshape(got['connection'][0].data, (3, 2)), A_beta,
                               atol=1e-12)
    twist = probe.received['body_frame/twist'][0].twist
    np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.angular.z],
                               -A_beta @ r_dot, atol=1e-12)
    M_r = inertial.shape_metric(config.chain, config.physics.model, r)
    assert got['kinetic_energy'][0].data == pytest.approx(0.5 * r_dot @ M_r @ r_dot,
                                                          rel=1e-12)
    # The same energy as the links' own: sum 1/2 xi_i^T M_i xi_i at zero momentum.
    links = config.chain.body_velocities(r, r_dot, -A @ r_dot).g
    assert got['kinetic_energy'][0].data == pytest.approx(
        inertial.kinetic_energy_of_links(config.chain, config.physics.model, links), rel=1e-12)


def test_wheeled_snake_publishes_nothing_at_a_singular_shape(graph_of):
    params = dict(CHAIN, **{'physics.model': 'wheeled',
                            'physics.wheels': ['tail', 'middle', 'head']})
    graph = graph_of(params, ['body_frame/twist'], subscribe={'connection': Float64MultiArray})
    probe, executor = graph.probe, graph.executor
    got = {'connection': graph.messages['connection']}
    names = CHAIN['chain.joint_names']
    # The straight snake: its three axles are parallel.
    probe.send_joints(names, [0.0, 0.0], [0.3, -0.2], stamp_msg(1.0))
    r, r_dot = np.array([0.6, -0.4]), np.array([0.3, -0.2])
    stamp = probe.send_joints(names, r, r_dot, stamp_msg(2.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'] and got[
        'connection'])
    assert [m.header.stamp for m in probe.received['body_frame/twist']] == [stamp]
    assert len(got['connection']) == 1
    config = build_config(params)
    A = wheeled.local_connection(config.chain, config.physics.model, r)
    np.testing.assert_allclose(np.reshape(got['connection'][0].data, (3, 2)),
                               connection_in_body_frame(config.body_frame.frame, r, A),
                               atol=1e-12)
    assert spin_until(executor, lambda: probe.warnings('shape r = [0, 0]', 'condition number'))

    def singular_reported():
        return any('shape r = [0, 0]' in values.get('last singular shape', '')
                   for values in graph.diagnostics())
    assert spin_until(executor, singular_reported, timeout=4.0)

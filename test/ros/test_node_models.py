"""
kinematics_node with the floating, perfect_fluid and wheeled models: energy, singular shapes.

In-process, as test_node_connection.py.  The numbers come from the readable models
(planar_kinematics.locomotion.inertial and .wheeled, which test/locomotion/test_models.py
holds to pinocchio's CRBA and to sympy's closed form).
"""

import numpy as np
from planar_kinematics.locomotion import inertial, wheeled
from planar_kinematics.locomotion.connection import connection_in_body_frame
import pytest
from std_msgs.msg import Float64, Float64MultiArray
from support.chains import UNEQUAL_SWIMMER
from support.harness import spin_until, stamp_msg
from support.model import model as hand_built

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
    # The chain, body frame and inertias built by hand from the parameters.
    expected = hand_built(params)
    chain = expected.chain
    physics = inertial.Inertia.from_description(
        chain, model, link_inertias=extra.get('chain.link_inertias'),
        fluid_density=extra.get('physics.fluid_density', 1.0),
        **({'link_aspect_ratio': extra['physics.link_aspect_ratio']}
           if 'physics.link_aspect_ratio' in extra else {}))
    A = inertial.local_connection(chain, physics, r)
    A_beta = connection_in_body_frame(expected.body_frame, r, A)
    np.testing.assert_allclose(np.reshape(got['connection'][0].data, (3, 2)), A_beta,
                               atol=1e-12)
    twist = probe.received['body_frame/twist'][0].twist
    np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.angular.z],
                               -A_beta @ r_dot, atol=1e-12)
    M_r = inertial.shape_metric(chain, physics, r)
    assert got['kinetic_energy'][0].data == pytest.approx(0.5 * r_dot @ M_r @ r_dot,
                                                          rel=1e-12)
    # The same energy as the links' own: sum 1/2 xi_i^T M_i xi_i at zero momentum.
    links = chain.body_velocities(r, r_dot, -A @ r_dot).g
    assert got['kinetic_energy'][0].data == pytest.approx(
        inertial.kinetic_energy_of_links(chain, physics, links), rel=1e-12)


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
    expected = hand_built(params)
    wheels = wheeled.Wheels.from_description(expected.chain, ['tail', 'middle', 'head'])
    A = wheeled.local_connection(expected.chain, wheels, r)
    np.testing.assert_allclose(np.reshape(got['connection'][0].data, (3, 2)),
                               connection_in_body_frame(expected.body_frame, r, A),
                               atol=1e-12)
    assert spin_until(executor, lambda: probe.warnings('shape r = [0, 0]', 'condition number'))

    def singular_reported():
        return any('shape r = [0, 0]' in values.get('last singular shape', '')
                   for values in graph.diagnostics())
    assert spin_until(executor, singular_reported, timeout=4.0)

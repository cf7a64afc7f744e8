"""
kinematics_node with the floating, perfect_fluid and wheeled models: energy, singular shapes.

In-process, as test_node_connection.py.  The numbers come from the readable models
(planar_kinematics.locomotion.inertial and .wheeled, which test/locomotion/test_models.py
holds to pinocchio's CRBA and to sympy's closed form).
"""

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
from planar_kinematics.locomotion import inertial, wheeled
from planar_kinematics.locomotion.connection import connection_in_body_frame
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_msgs.msg import Float64, Float64MultiArray
from support.harness import Probe, RELIABLE, spin_until, stamp_msg

pytestmark = pytest.mark.ros

CHAIN = {
    'chain.link_names': ['tail', 'middle', 'head'],
    'chain.link_lengths': [0.5, 0.8, 0.6],
    'chain.joint_names': ['alpha1', 'alpha2'],
    'twist.source': 'connection',
    'publish.connection': True,
}


def _node(context, params):
    return KinematicsNode(context=context, parameter_overrides=[
        Parameter(name, value=value) for name, value in params.items()])


@pytest.mark.parametrize('model, extra', [
    ('floating', {'chain.link_masses': [1.0, 2.0, 1.5], 'chain.link_inertias': [0.05, 0.2, 0.08]}),
    ('perfect_fluid', {'physics.fluid_density': 4.0, 'physics.link_aspect_ratio': 0.2}),
])
def test_inertial_models_publish_their_connection_and_kinetic_energy(graph_of, model, extra):
    params = dict(CHAIN, **extra, **{'physics.model': model, 'publish.kinetic_energy': True})
    graph = graph_of(params, ['body_frame/twist'])
    node, probe, executor = graph.node, graph.probe, graph.executor
    got = {'connection': [], 'kinetic_energy': []}
    probe.node.create_subscription(Float64MultiArray, 'connection', got['connection'].append, 10)
    probe.node.create_subscription(Float64, 'kinetic_energy', got['kinetic_energy'].append, 10)
    assert spin_until(executor, lambda: probe.matched(twist=False) and all(
        node.count_subscribers(topic) for topic in got))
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


def test_wheeled_snake_publishes_nothing_at_a_singular_shape(ros_context):
    params = dict(CHAIN, **{'physics.model': 'wheeled',
                            'physics.wheels': ['tail', 'middle', 'head']})
    node = _node(ros_context, params)
    probe = Probe(ros_context, ['body_frame/twist'])
    got = {'connection': [], 'diagnostics': []}
    probe.node.create_subscription(Float64MultiArray, 'connection', got['connection'].append, 10)
    probe.node.create_subscription(DiagnosticArray, '/diagnostics', got['diagnostics'].append,
                                   RELIABLE)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    executor.add_node(probe.node)
    names = CHAIN['chain.joint_names']
    try:
        assert spin_until(executor, lambda: probe.matched(twist=False) and node.count_subscribers(
            'connection'))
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
            return any(value.key == 'last singular shape' and 'shape r = [0, 0]' in value.value
                       for report in got['diagnostics'] for status in report.status
                       for value in status.values)
        assert spin_until(executor, singular_reported, timeout=4.0)
    finally:
        executor.shutdown(timeout_sec=1.0)
        probe.destroy()
        node.destroy_node()

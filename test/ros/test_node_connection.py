"""
kinematics_node with twist.source connection: no body_twist, connection and power topics.

In-process (one rclpy context per test), as test_node_inprocess.py; the numbers
come from the readable model in planar_kinematics.locomotion.connection, the
connection in beta by finite differences of beta's world pose (support.oracles).
"""

import time

from geometry_msgs.msg import TwistStamped
import numpy as np
from planar_kinematics.locomotion.connection import Drag, local_connection, power_metric
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.ros.node import KinematicsNode
import pytest
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float64, Float64MultiArray
from support.harness import spin_until, stamp_msg
from support.oracles import fd_connection_in_body_frame

pytestmark = pytest.mark.ros

SWIMMER = {
    'chain.link_names': ['tail', 'middle', 'head'],
    'chain.link_lengths': [0.3, 0.4, 0.3],
    'chain.joint_names': ['alpha1', 'alpha2'],
    'twist.source': 'connection',
    'physics.drag_coefficient': 2.5,
    'publish.connection': True,
    'publish.power': True,
    'odometry.enabled': True,
}


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


def _node(context, params):
    return KinematicsNode(context=context, parameter_overrides=[
        Parameter(name, value=value) for name, value in params.items()])


def test_connection_source_publishes_the_model(graph_of):
    graph = graph_of(SWIMMER, ['body_frame/twist'])
    node, probe, executor = graph.node, graph.probe, graph.executor
    got = {'connection': [], 'power': []}
    probe.node.create_subscription(Float64MultiArray, 'connection', got['connection'].append, 10)
    probe.node.create_subscription(Float64, 'power', got['power'].append, 10)
    assert spin_until(executor, lambda: probe.matched(twist=False) and all(
        node.count_subscribers(topic) for topic in ('connection', 'power')))
    assert node.count_subscribers('body_twist') == 0   # the probe publishes one
    assert not node.get_subscriptions_info_by_topic('body_twist')
    r, r_dot = [0.4, -0.7], [0.9, 0.3]
    stamp = probe.send_joints(SWIMMER['chain.joint_names'], r, r_dot, stamp_msg(2.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'] and
                      got['connection'] and got['power'])
    config = build_config(SWIMMER)
    drag = Drag.from_description(config.chain, 2.5, 2.0)
    A = local_connection(config.chain, drag, np.array(r))
    A_beta = fd_connection_in_body_frame(config.body_frame.frame, np.array(r), A)
    message = got['connection'][0]
    assert [d.label for d in message.layout.dim] == ['rows:v_x,v_y,omega',
                                                     'columns:alpha1,alpha2']
    assert [d.size for d in message.layout.dim] == [3, 2]
    np.testing.assert_allclose(np.reshape(message.data, (3, 2)), A_beta, atol=1e-12)
    twist = probe.received['body_frame/twist'][0]
    assert twist.header.stamp == stamp
    np.testing.assert_allclose([twist.twist.linear.x, twist.twist.linear.y,
                                twist.twist.angular.z], -A_beta @ r_dot, atol=1e-12)
    assert got['power'][0].data == pytest.approx(
        np.array(r_dot) @ power_metric(config.chain, drag, np.array(r)) @ r_dot, rel=1e-12)


def test_switching_to_topic_source_subscribes_body_twist(ros_context):
    node = _node(ros_context, SWIMMER)
    try:
        assert not node.get_subscriptions_info_by_topic('body_twist')
        result = node.set_parameters([Parameter('twist.source', value='topic')])[0]
        assert result.successful
        assert node._inputs.subscriptions['body_twist'] is not None
        result = node.set_parameters([Parameter('publish.power', value=False)])[0]
        assert result.successful and 'power' not in node._outputs.by_topic
    finally:
        node.destroy_node()


def test_body_twists_queued_before_switching_to_connection_source_are_harmless(ros_context):
    # The EventsExecutor delivers what a subscription queued even after it is destroyed:
    # the node must still read them as twists, not fail on the subscription now gone.
    node = _node(ros_context, dict(SWIMMER, **{'twist.source': 'topic',
                                               'odometry.enabled': False}))
    source = rclpy.create_node('twist_source', context=ros_context)
    executor = EventsExecutor(context=ros_context)
    try:
        publisher = source.create_publisher(TwistStamped, 'body_twist', qos_profile_sensor_data)
        executor.add_node(node)
        executor.add_node(source)
        deadline = time.monotonic() + 5.0
        while publisher.get_subscription_count() == 0 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert publisher.get_subscription_count() == 1
        for _ in range(10):   # and the node's side matches the publisher
            executor.spin_once(timeout_sec=0.05)
        for k in range(5):
            message = TwistStamped()
            message.header.stamp = stamp_msg(1.0 + k)
            message.twist.linear.x = 0.1
            publisher.publish(message)
        time.sleep(0.2)   # queued in the executor
        assert node.set_parameters([Parameter('twist.source', value='connection')])[0].successful
        assert node._inputs.subscriptions['body_twist'] is None
        for _ in range(10):
            executor.spin_once(timeout_sec=0.05)   # raised AttributeError before the fix
        # Taken as the twists they are (stamped 1 to 5 s), before or after the switch.
        assert node._pipeline.inputs.xi_time in (1.0, 2.0, 3.0, 4.0, 5.0)
        assert node._pipeline.inputs.xi.tolist() == [0.1, 0.0, 0.0]
    finally:
        executor.shutdown()
        source.destroy_node()
        node.destroy_node()


def test_fixed_chain_refuses_connection_at_start(ros_context):
    arm = {'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1.0, 1.0],
           'chain.joint_names': ['j1', 'j2'], 'chain.base': 'fixed',
           'twist.source': 'connection'}
    with pytest.raises(ValueError, match='twist.source = connection: needs chain.base mobile'):
        _node(ros_context, arm)


def test_min_perturbation_node_warns_about_shapes_off_its_grid(graph_of):
    params = dict(SWIMMER, **{'body_frame.type': 'min_perturbation',
                              'body_frame.min_perturbation.range': 0.5,
                              'body_frame.min_perturbation.points': 11})
    graph = graph_of(params, ['body_frame/twist'], model=False)
    probe, executor = graph.probe, graph.executor
    assert spin_until(executor, lambda: probe.matched(twist=False))
    names = SWIMMER['chain.joint_names']
    probe.send_joints(names, [0.9, 0.0], [0.1, 0.1], stamp_msg(1.0))
    assert spin_until(executor, lambda: probe.warnings('outside the min_perturbation grid'))
    assert not probe.received['body_frame/twist']
    inside = probe.send_joints(names, [0.2, -0.1], [0.1, 0.1], stamp_msg(1.5))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'])
    assert probe.received['body_frame/twist'][0].header.stamp == inside

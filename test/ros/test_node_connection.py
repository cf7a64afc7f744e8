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
import pytest
from rclpy.experimental import EventsExecutor
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float64, Float64MultiArray
from support import chains
from support.chains import TWO_LINK_ARM
from support.harness import spin_until, stamp_msg
from support.oracles import fd_connection_in_body_frame

pytestmark = pytest.mark.ros

SWIMMER = dict(chains.SWIMMER, **{'physics.drag_coefficient': 2.5, 'publish.connection': True,
                                  'publish.power': True, 'odometry.enabled': True})
OUTPUTS = {'connection': Float64MultiArray, 'power': Float64}


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


def test_connection_source_publishes_the_model(graph_of):
    graph = graph_of(SWIMMER, ['body_frame/twist'], subscribe=OUTPUTS)
    probe, executor, got = graph.probe, graph.executor, graph.messages
    assert probe.node.count_subscribers('body_twist') == 0   # the probe publishes one
    assert not graph.endpoints('body_twist', publishers=False)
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


def test_switching_to_topic_source_subscribes_body_twist(graph_of):
    graph = graph_of(SWIMMER, subscribe=OUTPUTS)
    assert not graph.endpoints('body_twist', publishers=False)
    result = graph.set_parameters({'twist.source': 'topic'})[0]
    assert result.successful
    assert graph.spin_until(lambda: graph.endpoints('body_twist', publishers=False))
    result = graph.set_parameters({'publish.power': False})[0]
    assert result.successful
    assert graph.spin_until(lambda: not graph.endpoints('power'))
    assert graph.endpoints('connection')


def test_body_twists_queued_before_switching_to_connection_source_are_harmless(graph_of):
    # The EventsExecutor delivers what a subscription queued even after it is destroyed:
    # the node must still read them as twists, not fail on the subscription now gone.
    graph = graph_of(dict(SWIMMER, **{'twist.source': 'topic', 'odometry.enabled': False}),
                     executor=EventsExecutor, match=False)
    publisher = graph.publisher('body_twist', TwistStamped, qos_profile_sensor_data)
    assert graph.spin_until(lambda: publisher.get_subscription_count() == 1)
    graph.spin_for(0.5)   # and the node's side matches the publisher
    for k in range(5):
        message = TwistStamped()
        message.header.stamp = stamp_msg(1.0 + k)
        message.twist.linear.x = 0.1
        publisher.publish(message)
    time.sleep(0.2)   # queued in the executor
    assert graph.set_parameters({'twist.source': 'connection'})[0].successful
    assert graph.spin_until(lambda: not graph.endpoints('body_twist', publishers=False))
    graph.spin_for(0.5)   # raised AttributeError before the fix
    # Taken as the twists they are, before or after the switch: none dropped.
    values = graph.wait_diagnostics()
    assert int(values['body_twist taken']) >= 1, values
    assert values['body_twist taken'] == values['body_twist received'], values
    assert values['body_twist dropped'] == '0', values


def test_fixed_chain_refuses_connection_at_start(graph_of):
    arm = dict(TWO_LINK_ARM, **{'twist.source': 'connection'})
    with pytest.raises(ValueError, match='twist.source = connection: needs chain.base mobile'):
        graph_of(arm)


def test_min_perturbation_node_warns_about_shapes_off_its_grid(graph_of):
    params = dict(SWIMMER, **{'body_frame.type': 'min_perturbation',
                              'body_frame.min_perturbation.range': 0.5,
                              'body_frame.min_perturbation.points': 11})
    graph = graph_of(params, ['body_frame/twist'], model=False)
    probe, executor = graph.probe, graph.executor
    names = SWIMMER['chain.joint_names']
    probe.send_joints(names, [0.9, 0.0], [0.1, 0.1], stamp_msg(1.0))
    assert spin_until(executor, lambda: probe.warnings('outside the min_perturbation grid'))
    assert not probe.received['body_frame/twist']
    inside = probe.send_joints(names, [0.2, -0.1], [0.1, 0.1], stamp_msg(1.5))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'])
    assert probe.received['body_frame/twist'][0].header.stamp == inside

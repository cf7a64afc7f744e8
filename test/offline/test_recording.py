"""
Recording the node's outputs into a rosbag2, and replaying its inputs offline.

In one process: the node (``KinematicsNode``), a probe that publishes inputs and
receives the outputs live, and the demo's ``Recorder`` writing every message as
received (raw CDR) into a bag with rosbags.  The bag, read back with rosbags'
deserializer, must hold exactly what arrived live; and planar_kinematics_bag run
on the recorded inputs must reproduce the live outputs (to 1e-12 relative).
"""

import os
import time

from geometry_msgs.msg import TwistStamped
import numpy as np
from planar_kinematics.demo import Recorder
from planar_kinematics.offline.bags import writing
from planar_kinematics.ros.node import KinematicsNode
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState
from support.model import Model
from support.tools import (CONFIG, JOINT_STATE, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           TWIST_STAMPED, xi_of)
import yaml

pytestmark = pytest.mark.ros

QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                 reliability=QoSReliabilityPolicy.RELIABLE,
                 durability=QoSDurabilityPolicy.VOLATILE)


def spin_until(executor, predicate, timeout=10.0):
    """Spin until predicate() or timeout; return predicate()."""
    deadline = time.monotonic() + timeout
    while not predicate() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.01)
    return predicate()


def world_aligned_swimmer(path):
    """Write the swimmer's params with odometry and world-aligned twists; return the path."""
    document = yaml.safe_load((CONFIG / 'three_link_swimmer.yaml').read_text(encoding='utf-8'))
    parameters = document['/**']['ros__parameters']
    parameters['odometry'] = {'enabled': True, 'world_frame': 'odom'}
    parameters['publish']['representation'] = 'world_aligned'
    path.write_text(yaml.safe_dump(document), encoding='utf-8')
    return path


@pytest.mark.parametrize('config_name, storage', [('three_link_swimmer.yaml', 'mcap'),
                                                  ('rp_arm.yaml', 'sqlite3'),
                                                  ('world_aligned', 'mcap')])
def test_bag_holds_what_arrived_live_and_replays_to_it(tmp_path, ros_context, config_name,
                                                       storage):
    body = config_name != 'world_aligned'
    config = CONFIG / config_name if body else world_aligned_swimmer(tmp_path / 'wa.yaml')
    model = Model.from_file(config)
    ns = f'/recording_{os.getpid()}'
    topics = {f'{ns}{topic}': frame for topic, frame in model.topic_table().items()}
    node = KinematicsNode(context=ros_context, cli_args=[
        '--ros-args', '--params-file', str(config), '-r', f'__ns:={ns}'])
    probe = rclpy.create_node('recording_probe', context=ros_context,
                              start_parameter_services=False)
    joint_pub = probe.create_publisher(JointState, f'{ns}/joint_states', QOS)
    twist_pub = probe.create_publisher(TwistStamped, f'{ns}/body_twist', QOS)
    live = {topic: [] for topic in topics}
    live_subscriptions = [probe.create_subscription(TwistStamped, topic, live[topic].append, QOS)
                          for topic in topics]
    executor = SingleThreadedExecutor(context=ros_context)
    bag = tmp_path / 'recorded'
    times, r, r_dot, xi = smooth_inputs(model.chain.n, 25, start=300.0, seed=7)
    try:
        with writing(bag, storage) as writer:
            recorder = Recorder(writer, context=ros_context)
            for topic in topics:
                assert recorder.record(topic, TWIST_STAMPED)
            recorder.record(f'{ns}/joint_states', JOINT_STATE)
            if model.mobile:
                recorder.record(f'{ns}/body_twist', TWIST_STAMPED)
            for each in (node, probe, recorder):
                executor.add_node(each)
            assert spin_until(executor, lambda: (
                joint_pub.get_subscription_count() >= 2
                and (not model.mobile or twist_pub.get_subscription_count() >= 2)
                and all(s.get_publisher_count() for s in live_subscriptions)
                and all(s.get_publisher_count()
                        for s in recorder.subscriptions_by_topic.values()
                        if s.topic_name in topics))), 'no match with the node'
            beta_topic = f'{ns}/body_frame/twist'
            for k, t in enumerate(times):
                sec, nanosec = split(t)
                if model.mobile:
                    twist = TwistStamped()
                    twist.header.stamp.sec, twist.header.stamp.nanosec = sec, nanosec
                    (twist.twist.linear.x, twist.twist.linear.y,
                     twist.twist.angular.z) = xi[k].tolist()
                    twist_pub.publish(twist)
                    assert spin_until(executor, lambda: recorder.counts[f'{ns}/body_twist']
                                      == k + 1)
                    for _ in range(3):   # let the node take it too
                        executor.spin_once(timeout_sec=0.005)
                joints = JointState(name=model.joint_names, position=r[k].tolist(),
                                    velocity=r_dot[k].tolist())
                joints.header.stamp.sec, joints.header.stamp.nanosec = sec, nanosec
                joint_pub.publish(joints)
                assert spin_until(executor, lambda: len(live[beta_topic]) == k + 1 and all(
                    recorder.counts[topic] == k + 1 for topic in topics)), f'sample {k}'
    finally:
        executor.shutdown()
        for each in (node, probe):
            each.destroy_node()

    recorded = read_bag(bag)
    for topic, (frame_id, _, _) in topics.items():
        got = recorded[topic]
        assert len(got) == len(live[topic]) == len(times), topic
        for k, ((_, msgtype, from_bag), from_live) in enumerate(zip(got, live[topic])):
            assert msgtype == TWIST_STAMPED
            assert stamp_of(from_bag) == stamp_of(from_live) == split(times[k])
            assert from_bag.header.frame_id == from_live.header.frame_id
            # CDR keeps doubles exactly.
            assert xi_of(from_bag).tolist() == xi_of(from_live).tolist()
            if body:
                assert from_bag.header.frame_id == frame_id
                np.testing.assert_allclose(
                    xi_of(from_bag), model.expected(r[k], r_dot[k], xi[k])[topic[len(ns):]],
                    rtol=0, atol=1e-12)
            else:
                assert from_bag.header.frame_id == 'odom'
    assert len(recorded[f'{ns}/joint_states']) == len(times)

    # Offline, from the recorded inputs: the same twists as the node's.
    result = run_tool('planar_kinematics_bag', '--params', config, '--joint-states',
                      f'{ns}/joint_states', '--body-twist', f'{ns}/body_twist', bag,
                      tmp_path / 'replayed')
    assert result.returncode == 0, result.stderr
    replayed = read_bag(tmp_path / 'replayed')
    assert set(replayed) == set(model.topic_table())
    for topic in topics:
        again = replayed[topic[len(ns):]]
        assert [stamp_of(m) for _, _, m in again] == [stamp_of(m) for m in live[topic]]
        assert [m.header.frame_id for _, _, m in again] == [m.header.frame_id
                                                            for m in live[topic]]
        got = np.array([xi_of(m) for _, _, m in again])
        want = np.array([xi_of(m) for m in live[topic]])
        # The bag tool's promise: the node's twists to 1e-12 relative (of each twist).
        assert np.all(np.abs(got - want) <= 1e-12 * np.abs(want).max(axis=-1, keepdims=True)), \
            topic

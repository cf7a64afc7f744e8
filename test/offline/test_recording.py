"""
Recording the node's outputs into a rosbag2, and replaying its inputs offline.

In one process: conftest's ``graph_of`` (the node, a probe that publishes inputs
and receives the outputs live, one executor), and the demo's ``Recorder``
writing every message as received (raw CDR) into a bag with rosbags.  The bag,
read back with rosbags' deserializer, must hold exactly what arrived live; and
planar_kinematics_bag run on the recorded inputs must reproduce the live outputs
(to 1e-12 relative).
"""

import os

from builtin_interfaces.msg import Time
import numpy as np
from planar_kinematics.demo import Recorder
from planar_kinematics.offline.bags import writing
import pytest
from support.model import Model, read_config, write_params
from support.tools import (CONFIG, JOINT_STATE, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           TWIST_STAMPED, xi_of)

pytestmark = pytest.mark.ros


def world_aligned_swimmer(path):
    """Write the swimmer's params with odometry and world-aligned twists; return the path."""
    return write_params(path, dict(read_config('three_link_swimmer.yaml'), **{
        'odometry.enabled': True, 'odometry.world_frame': 'odom',
        'publish.representation': 'world_aligned'}))


@pytest.mark.parametrize('config_name, storage', [('three_link_swimmer.yaml', 'mcap'),
                                                  ('rp_arm.yaml', 'sqlite3'),
                                                  ('world_aligned', 'mcap')])
def test_bag_holds_what_arrived_live_and_replays_to_it(tmp_path, ros_context, graph_of,
                                                       config_name, storage):
    body = config_name != 'world_aligned'
    config = CONFIG / config_name if body else world_aligned_swimmer(tmp_path / 'wa.yaml')
    model = Model.from_file(config)
    ns = f'/recording_{os.getpid()}'
    topics = {f'{ns}{topic}': frame for topic, frame in model.topic_table().items()}
    graph = graph_of(cli_args=['--ros-args', '--params-file', str(config), '-r', f'__ns:={ns}'],
                     topics=list(topics), name='recording_probe',
                     joint_topic=f'{ns}/joint_states', twist_topic=f'{ns}/body_twist',
                     match=False)
    probe = graph.probe
    live = {topic: probe.received[topic] for topic in topics}
    bag = tmp_path / 'recorded'
    times, r, r_dot, xi = smooth_inputs(model.chain.n, 25, start=300.0, seed=7)
    with writing(bag, storage) as writer:
        recorder = Recorder(writer, context=ros_context)
        for topic in topics:
            assert recorder.record(topic, TWIST_STAMPED)
        recorder.record(f'{ns}/joint_states', JOINT_STATE)
        if model.mobile:
            recorder.record(f'{ns}/body_twist', TWIST_STAMPED)
        graph.executor.add_node(recorder)
        try:
            assert graph.spin_until(lambda: (
                probe.joint_pub.get_subscription_count() >= 2
                and (not model.mobile or probe.twist_pub.get_subscription_count() >= 2)
                and probe.matched(topics, twist=model.mobile)
                and all(s.get_publisher_count()
                        for s in recorder.subscriptions_by_topic.values()
                        if s.topic_name in topics)), 10.0), 'no match with the node'
            beta_topic = f'{ns}/body_frame/twist'
            for k, t in enumerate(times):
                stamp = Time(sec=split(t)[0], nanosec=split(t)[1])
                if model.mobile:
                    graph.twist(xi[k].tolist(), stamp)   # the node took it (/diagnostics)
                    assert graph.spin_until(lambda: recorder.counts[f'{ns}/body_twist']
                                            == k + 1, 10.0)
                probe.send_joints(model.joint_names, r[k], r_dot[k], stamp)
                assert graph.spin_until(lambda: len(live[beta_topic]) == k + 1 and all(
                    recorder.counts[topic] == k + 1 for topic in topics), 10.0), f'sample {k}'
        finally:
            graph.executor.remove_node(recorder)
            recorder.destroy_node()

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

"""
The node's output table (planar_kinematics.ros.outputs), without a running graph.

What users script against is written out here by hand: every topic a
configuration enables, its message type and its QoS.  The fillers are run on
the pipeline's own updates; their numbers are checked against the core and
finite differences by the node tests (test_node_inprocess.py, test_node_world.py,
test_tf.py, test_covariance.py), here only which slot goes to which topic.
"""

import math

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, TwistStamped, TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
import numpy as np
from planar_kinematics.core.chain import POINTS
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.schema import EVERY_OUTPUT
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from planar_kinematics.ros import messages, outputs
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSReliabilityPolicy
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64, Float64MultiArray
from support.chains import TAIL_MID_HEAD
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

THREE = dict(TAIL_MID_HEAD, **{'frame_prefix': 'r1/'})
EVERYTHING = {**THREE, **EVERY_OUTPUT, 'publish.frames': ['proximal', 'medial']}
LINK_FRAMES = ['tail_proximal', 'mid_proximal', 'head_proximal', 'tail', 'mid', 'head']


def _expected_everything():
    """Return [(topic, type, depth)] of EVERYTHING, in publishing order, written out."""
    topics = [(f'link_twists/{f}', TwistStamped, 10) for f in LINK_FRAMES]
    topics += [('body_frame/twist', TwistStamped, 10)]
    topics += [(f'link_twists_cov/{f}', TwistWithCovarianceStamped, 10) for f in LINK_FRAMES]
    topics += [('body_frame/twist_cov', TwistWithCovarianceStamped, 10)]
    topics += [('odom', Odometry, 10), ('link_poses', PoseArray, 10),
               ('link_poses/world', PoseArray, 10), ('markers', MarkerArray, 10)]
    topics += [(f'jacobians/{f}', Float64MultiArray, 10) for f in LINK_FRAMES + ['body_frame']]
    topics += [('link_twists_all', MultiDOFJointTrajectory, 10)]
    if messages.TFMessage is not None:
        topics += [('/tf', messages.TFMessage, 100)]
    topics += [('connection', Float64MultiArray, 10), ('power', Float64, 10),
               ('/diagnostics', DiagnosticArray, 10)]
    return topics


def test_every_output_of_an_all_on_config_keeps_its_topic_type_and_qos():
    enabled = outputs.enabled(build_config(EVERYTHING))
    assert [(topic, output.msg_type, output.qos.depth) for topic, output, _, _ in enabled] \
        == _expected_everything()
    for topic, output, message, _ in enabled:
        assert output.qos.reliability == QoSReliabilityPolicy.RELIABLE, topic
        assert output.qos.durability == QoSDurabilityPolicy.VOLATILE, topic
        assert output.qos.history == QoSHistoryPolicy.KEEP_LAST, topic
        if output.kind == 'link_twists':   # serialized (pipeline/wire.py), of its frame
            assert isinstance(message, wire.TwistStamped), topic
        elif output.kind != 'tf':   # tf's is a TfOutput: its message inside
            assert isinstance(message, output.msg_type), topic
    assert len({topic for topic, *_ in enabled}) == len(enabled)   # one entry per topic


def test_defaults_enable_the_twists_and_diagnostics_only():
    enabled = outputs.enabled(build_config(THREE))
    assert [topic for topic, *_ in enabled] == [
        'link_twists/tail', 'link_twists/mid', 'link_twists/head', 'body_frame/twist',
        '/diagnostics']
    without = outputs.enabled(build_config(dict(THREE, **{'diagnostics.enabled': False})))
    assert '/diagnostics' not in [topic for topic, *_ in without]
    # Published on a timer, not per update.
    assert [output.fill for topic, output, *_ in enabled if topic == '/diagnostics'] == [None]


def test_each_kind_is_one_entry_of_the_table():
    kinds = [output.kind for output in outputs.OUTPUTS]
    assert len(set(kinds)) == len(kinds)
    assert kinds[0] == 'link_twists'   # subscribers of one update get the twists first


def _update(config):
    pipeline = Pipeline(config)
    assert pipeline.body_twist(1.0, (0.3, -0.1, 0.2), [0.01] * 36) is None
    r, r_dot = [0.4, -0.7], [0.9, 0.3]
    pipeline.joint_state(0.9, ['a1', 'a2'], [0.35, -0.72], r_dot)
    update = pipeline.joint_state(1.0, ['a1', 'a2'], r, r_dot)
    assert update.outcome == PUBLISHED
    return update


def test_fillers_put_each_slot_on_its_topic():
    config = build_config(EVERYTHING)
    update = _update(config)
    filled = {}
    for topic, output, message, slot in outputs.enabled(config):
        if output.fill is None:
            continue
        result = output.fill(message, outputs.Stamp(1, 0), update, slot)
        assert result is not None, topic
        if isinstance(result, bytes):   # serialized by pipeline/wire.py: read back by rclpy
            result = deserialize_message(result, output.msg_type)
        assert isinstance(result, output.msg_type), topic
        filled[topic] = result
    for k, point in enumerate(['proximal', 'medial']):
        for i, link in enumerate(['tail', 'mid', 'head']):
            frame = link if point == 'medial' else f'{link}_{point}'
            twist = filled[f'link_twists/{frame}']
            assert twist.header.frame_id == 'r1/' + frame
            xi = update.links[POINTS.index(point)][i]
            assert (twist.twist.linear.x, twist.twist.linear.y, twist.twist.angular.z) == \
                tuple(float(v) for v in xi)
            cov = filled[f'link_twists_cov/{frame}']
            assert cov.header.frame_id == 'r1/' + frame
            np.testing.assert_array_equal(
                [cov.twist.twist.linear.x, cov.twist.twist.linear.y, cov.twist.twist.angular.z],
                update.covariances.links[POINTS.index(point)][i])
            J = update.world.jacobians[0][POINTS.index(point)][i]
            np.testing.assert_array_equal(filled[f'jacobians/{frame}'].data, J.ravel())
    beta = filled['body_frame/twist']
    assert beta.header.frame_id == 'r1/body'
    np.testing.assert_array_equal(
        [beta.twist.linear.x, beta.twist.linear.y, beta.twist.angular.z], update.beta)
    np.testing.assert_array_equal(filled['jacobians/body_frame'].data,
                                  update.world.jacobians[1].ravel())
    assert filled['odom'].header.frame_id == 'odom'
    assert filled['odom'].child_frame_id == 'r1/body'
    assert filled['link_poses'].header.frame_id == 'r1/body'
    assert filled['link_poses/world'].header.frame_id == 'odom'
    assert math.isfinite(filled['power'].data) and filled['power'].data > 0.0
    for topic, message in filled.items():
        if hasattr(message, 'header'):
            assert (message.header.stamp.sec, message.header.stamp.nanosec) == (1, 0), topic


def test_beta_s_twist_with_covariance_carries_the_prefixed_body_frame_id():
    # A multi-robot filter fuses body_frame/twist_cov by its frame id: robot 2's beta.
    config = build_config(dict(THREE, **{'frame_prefix': 'robot2/', 'body_frame.name': 'trunk',
                                         'twist.covariance': True}))
    update = _update(config)
    by_topic = {topic: (output, message, slot)
                for topic, output, message, slot in outputs.enabled(config)}
    output, message, slot = by_topic['body_frame/twist_cov']
    filled = output.fill(message, outputs.Stamp(1, 0), update, slot)
    assert filled.header.frame_id == 'robot2/trunk'
    np.testing.assert_array_equal(
        [filled.twist.twist.linear.x, filled.twist.twist.linear.y, filled.twist.twist.angular.z],
        update.covariances.beta)
    covariance = np.array(filled.twist.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
    np.testing.assert_array_equal(covariance, update.covariances.sigma_beta)


def test_pieces_an_update_lacks_are_not_published():
    # An update without world outputs (as when odometry has nothing to integrate) or power.
    config = build_config(dict(THREE, **{'odometry.enabled': True, 'publish.link_poses': True}))
    pipeline = Pipeline(config)
    pipeline.body_twist(1.0, (0.3, -0.1, 0.2))
    update = pipeline.joint_state(1.0, ['a1', 'a2'], [0.4, -0.7], [0.9, 0.3])
    assert update.outcome == PUBLISHED
    by_topic = {topic: (output, message, slot)
                for topic, output, message, slot in outputs.enabled(config)}
    assert 'power' not in by_topic   # disabled: not in the table's answer at all
    for topic in ('link_twists/mid', 'body_frame/twist'):
        output, message, slot = by_topic[topic]
        assert output.fill(message, outputs.Stamp(1, 0), update, slot) is not None
    no_world = update._replace(world=None)
    for topic in ('odom', 'link_poses', 'link_poses/world'):
        output, message, slot = by_topic[topic]
        assert output.fill(message, outputs.Stamp(1, 0), no_world, slot) is None, topic

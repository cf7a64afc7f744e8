"""
In-process tests of KinematicsNode: one rclpy context, node and probe per test.

Each test builds the node with ``parameter_overrides`` through conftest's
``graph_of`` (support.harness.Graph): a probe node that publishes joint states
and body twists and records every output twist, /rosout line and /diagnostics
report, both spun in one SingleThreadedExecutor with bounded loops.  The node is
observed only through its topics, parameters and the ROS graph.
Every published twist is checked against the core (``body_velocities``) and
against finite differences of the core's forward kinematics (support.oracles).

Stamps are synthetic (seconds with dyadic fractions, exactly representable)
unless a test is about zero stamps.
"""

import math
import struct

from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
import numpy as np
from planar_kinematics.pipeline import wire
import pytest
from rcl_interfaces.msg import Log
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSReliabilityPolicy
from support import chains
from support.chains import FIVE_LINK, FIXED_RP_TOOL, FOUR_LINK
from support.harness import RELIABLE, stamp_msg
from support.oracles import check_outputs, expected_core

pytestmark = pytest.mark.ros

NAN, INF = float('nan'), float('inf')

THREE_LINK = dict(chains.THREE_LINK, **{
    'chain.base_link': 'link2', 'publish.frames': ['proximal', 'medial', 'distal']})
FIXED_THREE = {
    'chain.link_names': ['a1_link', 'a2_link', 'a3_link'],
    'chain.link_lengths': [2.0, 1.0, 0.5],
    'chain.joint_names': ['a1', 'a2', 'a3'],
    'chain.base': 'fixed',
    'chain.base_pose': [0.25, -0.5, 0.75],
    'body_frame.type': 'link',
    'body_frame.link': 'a3_link',
    'body_frame.point': 'distal',
    'body_frame.name': 'tool',
    'publish.frames': ['medial', 'distal'],
}
MOBILE_FOUR = dict(FOUR_LINK, **{'chain.link_masses': [1.0, 2.0, 1.5, 0.5],
                                 'publish.frames': ['medial']})

CASES = {
    'mobile3_com_mean_base_prefix': dict(THREE_LINK, frame_prefix='robot1/'),
    'mobile4_centered_prismatic_middle_base_first': dict(
        MOBILE_FOUR, **{'chain.joint_types': ['revolute', 'prismatic', 'revolute'],
                        'chain.base_link': 's1', 'body_frame.type': 'centered',
                        'publish.frames': ['medial', 'distal']}),
    'mobile4_centered_revolute_middle_body': dict(
        MOBILE_FOUR, **{'body_frame.type': 'centered', 'twist.input_frame': 'body',
                        'chain.base_link': 's4', 'publish.frames': ['proximal']}),
    'mobile5_link_distal_offset_body': dict(
        FIVE_LINK, **{'chain.joint_types': ['revolute', 'revolute', 'prismatic', 'revolute'],
                      'body_frame.type': 'link', 'body_frame.link': 'l4',
                      'body_frame.point': 'distal', 'body_frame.offset': [0.1, -0.2, 0.3],
                      'body_frame.name': 'head', 'twist.input_frame': 'body',
                      'publish.frames': ['proximal', 'medial', 'distal'],
                      'frame_prefix': 'snake/'}),
    'mobile3_centered_odd_body': dict(THREE_LINK, **{'body_frame.type': 'centered',
                                                     'twist.input_frame': 'body'}),
    'mobile4_com_mean_offset_body': dict(
        MOBILE_FOUR, **{'twist.input_frame': 'body', 'body_frame.offset': [0.2, 0.1, -0.4],
                        'publish.frames': ['proximal', 'distal']}),
    'mobile3_link_proximal_base': dict(THREE_LINK, **{'body_frame.type': 'link',
                                                      'body_frame.link': 'link1',
                                                      'body_frame.point': 'proximal',
                                                      'chain.base_link': 'link3'}),
    'fixed_rp_arm': FIXED_RP_TOOL,
    'fixed3_com_mean_offset_prefix': dict(
        FIXED_THREE, **{'body_frame.type': 'com_mean', 'body_frame.offset': [0.5, 0.25, 1.0],
                        'chain.link_masses': [3.0, 1.0, 2.0], 'frame_prefix': 'arm/',
                        'publish.frames': ['proximal', 'medial', 'distal']}),
    'fixed2_centered_prismatic_middle': {
        'chain.link_names': ['p1', 'p2'], 'chain.link_lengths': [0.8, 0.6],
        'chain.joint_names': ['rot', 'slide'], 'chain.joint_types': ['revolute', 'prismatic'],
        'chain.base': 'fixed', 'chain.base_pose': [-1.0, 2.0, -2.5],
        'body_frame.type': 'centered', 'publish.frames': ['proximal', 'distal']},
    'fixed2_centered_revolute_middle': {
        'chain.link_names': ['p1', 'p2'], 'chain.link_lengths': [0.8, 0.6],
        'chain.joint_names': ['rot', 'rot2'], 'chain.base': 'fixed',
        'body_frame.type': 'centered', 'publish.frames': ['medial']},
}


def random_state(rng, m):
    """Return (r, r_dot, xi) away from singular or trivial values."""
    n = len(m.joint_names)
    r = rng.uniform(0.2, 1.2, n) * rng.choice([-1.0, 1.0], n)
    r_dot = rng.uniform(-1.0, 1.0, n)
    xi = rng.uniform(-1.0, 1.0, 3)
    return r, r_dot, xi


# -- outputs against the core and finite differences ---------------------------------

@pytest.mark.parametrize('case', sorted(CASES))
def test_outputs_match_core_and_finite_differences(graph_of, case):
    h = graph_of(CASES[case])
    rng = np.random.default_rng(sorted(CASES).index(case))
    for k in range(2):
        r, r_dot, xi = random_state(rng, h.model)
        t = 100.0 + k * 0.125
        if h.model.mobile:
            h.twist(xi, t)
        h.step(r, r_dot, t, xi if h.model.mobile else None)
        if h.model.mobile and h.model.input_frame == 'body':
            beta = h.probe.outputs_at(stamp_msg(t))['body_frame/twist']
            np.testing.assert_allclose(
                [beta.twist.linear.x, beta.twist.linear.y, beta.twist.angular.z], xi,
                atol=1e-12, err_msg='input_frame body: beta must move with the input twist')
    # Exactly the expected link topics exist.
    wanted = {'/' + t for t in h.model.topics() if t.startswith('link_twists/')}

    def link_topics():
        return {name for name, _ in h.probe.node.get_topic_names_and_types()
                if name.startswith('/link_twists/')}
    h.spin_until(lambda: link_topics() == wanted, 2.0)
    assert link_topics() == wanted


def _xcdr2(fields):
    """
    Return fields as PLAIN_CDR2, little endian (encapsulation 00 07), as DDS-XTypes 1.3 lays it.

    XCDR2 aligns no field past 4 bytes and, for these final types, adds no
    delimiter; rclpy (Fast CDR 2) reads it, pipeline/wire.py reads only XCDR1.

    :param fields: (struct format of one field, values) in order; 's' a string
    """
    data = b'\x00\x07\x00\x00'
    for kind, values in fields:
        data += b'\0' * (-(len(data) - 4) % 4)
        if kind == 's':
            text = values.encode('utf-8') + b'\0'
            data += struct.pack('<I', len(text)) + text
        else:
            data += struct.pack('<' + kind, *values)
    return data


def xcdr2_twist(stamp, xi):
    """Return a TwistStamped (frame id 'base') as XCDR2."""
    return _xcdr2([('iI', (stamp.sec, stamp.nanosec)), ('s', 'base'),
                   ('6d', (xi[0], xi[1], 0.0, 0.0, 0.0, xi[2]))])


def xcdr2_joint_state(stamp, names, r, r_dot):
    """Return a JointState (no efforts) as XCDR2."""
    fields = [('iI', (stamp.sec, stamp.nanosec)), ('s', ''), ('I', (len(names),))]
    fields += [('s', name) for name in names]
    for values in (r, r_dot, ()):
        fields += [('I', (len(values),)), (f'{len(values)}d', tuple(values))]
    return _xcdr2(fields)


def test_inputs_the_wire_readers_decline_take_rclpys_way(graph_of):
    # The node reads joint_states and body_twist from their bytes (pipeline/wire.py); a
    # layout the readers do not expect (XCDR2, which a DDS set to XTypes 1.3 data
    # representation writes) goes to rclpy's deserializer, with the same answers.
    h = graph_of(CASES['mobile3_com_mean_base_prefix'])
    rng = np.random.default_rng(7)
    for k in range(2):
        r, r_dot, xi = random_state(rng, h.model)
        stamp = stamp_msg(50.0 + k)
        twist_bytes = xcdr2_twist(stamp, xi)
        joint_bytes = xcdr2_joint_state(stamp, h.model.joint_names, r, r_dot)
        # The premise: these are bytes the wire readers decline.
        assert wire.read_twist(twist_bytes, False) is None
        assert wire.JointStateReader().read(joint_bytes) is None
        h.probe.send_twist_bytes(twist_bytes)
        h.twist_taken()
        h.probe.joint_pub.publish(joint_bytes)
        check_outputs(h.model, h.wait(stamp), r, r_dot, xi, stamp)


def test_bytes_that_are_no_message_are_dropped_with_a_warning(graph_of):
    # A publisher can send any bytes (rclpy's publish of bytes): neither wire.py nor rclpy
    # can read these; the node warns, counts them and answers the next good message.
    h = graph_of(CASES['mobile3_com_mean_base_prefix'])
    garbage = b'\x00\x01\x00\x00\xff\xff'
    h.probe.joint_pub.publish(garbage)
    h.probe.twist_pub.publish(garbage)
    for topic, kind in (('joint_states', 'sensor_msgs/JointState'),
                        ('body_twist', 'geometry_msgs/TwistStamped')):
        (line,) = h.wait_warning(f'{topic}: a message of 6 bytes is not a {kind}')
        assert line.endswith('; dropped'), line
    h.wait_diagnostics(lambda v: v.get('dropped: joint_states/undecodable') == '1'
                       and v.get('dropped: body_twist/undecodable') == '1')
    r, r_dot, xi = random_state(np.random.default_rng(3), h.model)
    h.twist(xi, 60.0)
    h.step(r, r_dot, 60.0, xi)


def test_fixed_chain_ignores_body_twist_topic(graph_of):
    h = graph_of(FIXED_THREE)
    node = h.probe.node
    assert h.spin_until(lambda: node.count_subscribers('/joint_states') >= 1)
    assert node.count_subscribers('/body_twist') == 0


def test_qos_of_inputs_and_outputs(graph_of):
    h = graph_of(THREE_LINK)

    def info(kind, topic):
        return h.endpoints(topic, publishers=kind == 'publishers')

    assert h.spin_until(lambda: info('subscriptions', '/body_twist')
                        and info('subscriptions', '/joint_states')
                        and info('publishers', '/link_twists/link2')
                        and info('publishers', '/body_frame/twist'))
    for topic in ('/joint_states', '/body_twist'):
        (sub,) = info('subscriptions', topic)
        assert sub.qos_profile.reliability == QoSReliabilityPolicy.BEST_EFFORT, topic
    for topic in ('/link_twists/link2', '/link_twists/link1_proximal', '/body_frame/twist'):
        (pub,) = info('publishers', topic)
        assert pub.qos_profile.reliability == QoSReliabilityPolicy.RELIABLE, topic
        assert pub.qos_profile.durability == QoSDurabilityPolicy.VOLATILE, topic


# -- joint-state handling ----------------------------------------------------------------

def test_subset_joint_states_with_unrelated_joints(graph_of):
    h = graph_of(MOBILE_FOUR)
    xi = np.array([0.3, -0.2, 0.5])
    h.twist(xi, 10.0)
    a = h.joints([0.3, 5.0], [0.1, 1.0], 10.0, names=['j2', 'gripper'])
    b = h.joints([-7.0, 0.6, -0.4], [2.0, -0.5, 0.25], 10.125, names=['wheel', 'j3', 'j1'])
    outputs = h.wait(b)
    check_outputs(h.model, outputs, [-0.4, 0.3, 0.6], [0.25, 0.1, -0.5], xi, b)
    c = h.joints([0.9], [-0.75], 10.25, names=['j2'])
    outputs = h.wait(c)
    check_outputs(h.model, outputs, [-0.4, 0.9, 0.6], [0.25, -0.75, -0.5], xi, c)
    h.no_output_at(a)


def test_non_finite_value_of_unrelated_joint_is_not_an_error(graph_of):
    h = graph_of(FIXED_THREE)
    r, r_dot = [0.5, -0.25, 1.0], [0.1, 0.2, -0.3]
    sent = h.joints(r + [NAN], r_dot + [INF], 5.0, names=['a1', 'a2', 'a3', 'camera_tilt'])
    check_outputs(h.model, h.wait(sent), r, r_dot, None, sent)


def test_velocity_estimated_from_consecutive_stamps(graph_of):
    h = graph_of(dict(CASES['fixed_rp_arm'],
                      **{'joint_states.velocity_estimator': 'finite_difference'}))
    q1, q2 = np.array([0.5, 0.25]), np.array([0.625, 0.125])
    h.joints(q1, None, 20.0)
    s2 = h.joints(q2, None, 20.25)
    check_outputs(h.model, h.wait(s2), q2, (q2 - q1) / 0.25, None, s2)
    # Only alpha moves on: its rate from its own last stamp, delta keeps its rate.
    s3 = h.joints([0.25], None, 20.75, names=['alpha'])
    rate = np.array([(0.25 - 0.625) / 0.5, (0.125 - 0.25) / 0.25])
    check_outputs(h.model, h.wait(s3), [0.25, 0.125], rate, None, s3)
    # A velocity array wins over the estimate.
    s4 = h.joints([0.5, 0.5], [1.5, -2.0], 21.0)
    check_outputs(h.model, h.wait(s4), [0.5, 0.5], [1.5, -2.0], None, s4)


def test_a_start_without_velocities_is_no_warning(graph_of):
    # A driver that sends positions only: its first JointState waits for the second.
    h = graph_of(CASES['fixed_rp_arm'])
    h.joints([0.5, 0.25], None, 20.0)
    s2 = h.joints([0.625, 0.125], None, 20.25)
    h.wait(s2)
    h.spin_until(lambda: any('second stamped' in log.msg for log in h.probe.logs))
    said = [log for log in h.probe.logs if 'second stamped' in log.msg]
    assert len(said) == 1 and said[0].level == Log.INFO, [(log.level, log.msg) for log in said]
    assert not h.probe.warnings(), h.probe.warnings()


def test_ros2_control_nan_velocities_are_estimated_the_finite_ones_kept(graph_of):
    # joint_state_broadcaster sends NaN for a joint without a velocity state interface.
    h = graph_of(dict(FIXED_THREE, **{'joint_states.velocity_estimator': 'finite_difference'}))
    h.joints([0.5, -0.25, 1.0], [0.1, NAN, NAN], 30.0)
    sent = h.joints([0.625, -0.125, 0.75], [0.2, NAN, NAN], 30.25)
    check_outputs(h.model, h.wait(sent), [0.625, -0.125, 0.75], [0.2, 0.5, -1.0], None, sent)
    h.all_finite()


def test_a_ros2_control_stream_is_answered_by_the_default_estimator(graph_of):
    h = graph_of(FIXED_THREE)
    answered = 0
    for k in range(20):
        t = 40.0 + 0.01 * k
        sent = h.joints([0.5 + 0.1 * t, -0.25, math.sin(t)], [NAN, 0.0, NAN], t)
        if k:
            answered += len(h.wait(sent)) == len(h.model.topics())
    assert answered == 19   # all but the first, which starts the estimate
    h.all_finite()


def test_repeated_stamp_without_velocity_publishes_nothing_non_finite(graph_of):
    h = graph_of(CASES['fixed_rp_arm'])
    h.joints([0.5, 0.25], None, 20.0)
    s2 = h.joints([0.625, 0.125], None, 20.25)
    h.wait(s2)
    h.joints([0.75, 0.0], None, 20.25)
    s4 = h.joints([0.875, 0.25], None, 20.5)
    outputs = h.wait(s4)
    assert len(outputs) == len(h.model.topics()), 'no answer after a repeated stamp'
    h.all_finite()


def test_velocity_zero_without_estimation(graph_of):
    h = graph_of(dict(CASES['fixed_rp_arm'], **{'joint_states.estimate_velocity': False}))
    sent = h.joints([0.5, 0.25], None, 20.0)
    check_outputs(h.model, h.wait(sent), [0.5, 0.25], [0.0, 0.0], None, sent)
    sent = h.joints([0.75, 0.5], None, 20.5)
    check_outputs(h.model, h.wait(sent), [0.75, 0.5], [0.0, 0.0], None, sent)


def test_zero_stamp_uses_node_clock(graph_of):
    h = graph_of(dict(THREE_LINK, **{'publish.frames': ['medial']}))
    xi = np.array([0.1, 0.2, -0.3])
    clock = h.probe.node.get_clock()   # the system time, as the node's (no use_sim_time)
    before = clock.now().nanoseconds
    h.twist(xi, 0.0)
    h.joints([0.4, -0.6], [0.5, 0.25], 0.0)
    topics = h.model.topics()
    assert h.spin_until(lambda: all(h.probe.received[t] for t in topics))
    after = clock.now().nanoseconds
    outputs = {t: h.probe.received[t][0] for t in topics}
    stamp = outputs['body_frame/twist'].header.stamp
    assert before <= stamp.sec * 10 ** 9 + stamp.nanosec <= after
    check_outputs(h.model, outputs, [0.4, -0.6], [0.5, 0.25], xi, stamp)


def test_stamp_of_zero_seconds_and_some_nanoseconds_is_the_message_time(graph_of):
    # Only (0 s, 0 ns) means "no stamp": (0 s, 250 ms) is a time like any other (a simulator
    # starting at zero), on the twist and on the joint state.
    h = graph_of(dict(THREE_LINK, **{'publish.frames': ['medial']}))
    stamp = stamp_msg(0.25)
    assert (stamp.sec, stamp.nanosec) == (0, 250_000_000)
    xi = np.array([0.1, 0.2, -0.3])
    h.twist(xi, stamp)
    h.joints([0.4, -0.6], [0.5, 0.25], stamp)
    topics = h.model.topics()
    assert h.spin_until(lambda: all(h.probe.received[t] for t in topics))
    outputs = {t: h.probe.received[t][0] for t in topics}
    got = {t: (m.header.stamp.sec, m.header.stamp.nanosec) for t, m in outputs.items()}
    assert got == dict.fromkeys(topics, (0, 250_000_000)), f'stamps replaced: {got}'
    check_outputs(h.model, outputs, [0.4, -0.6], [0.5, 0.25], xi, stamp)


# -- body twist ----------------------------------------------------------------------

def test_no_twist_publishes_nothing_and_stale_twist_too(graph_of):
    h = graph_of(THREE_LINK)
    r, r_dot = [0.3, -0.5], [0.2, 0.1]
    none = h.joints(r, r_dot, 29.0)
    assert h.wait_warning('twist'), 'no warning about the missing body_twist'
    xi1 = np.array([0.5, 0.1, -0.2])
    h.twist(xi1, 30.0)
    fresh = h.joints(r, r_dot, 30.25)
    check_outputs(h.model, h.wait(fresh), r, r_dot, xi1, fresh)
    stale = h.joints(r, r_dot, 30.75)
    # The next twist is stale for 30.75 too, whichever the node takes first.
    xi2 = np.array([-0.25, 0.4, 0.3])
    h.twist(xi2, 31.5)
    again = h.joints(r, r_dot, 31.625)
    check_outputs(h.model, h.wait(again), r, r_dot, xi2, again)
    h.no_output_at(none)
    h.no_output_at(stale)


def test_twist_timeout_parameter(graph_of):
    h = graph_of(dict(THREE_LINK, **{'twist.timeout': 2.0}))
    xi = np.array([0.5, 0.1, -0.2])
    h.twist(xi, 30.0)
    late = h.joints([0.1, 0.2], [0.3, 0.4], 31.5)
    check_outputs(h.model, h.wait(late), [0.1, 0.2], [0.3, 0.4], xi, late)
    stale = h.joints([0.1, 0.2], [0.3, 0.4], 32.25)
    h.twist(xi, 35.0)
    sentinel = h.joints([0.1, 0.2], [0.3, 0.4], 35.0)
    h.wait(sentinel)
    h.no_output_at(stale)


def test_assume_zero(graph_of):
    h = graph_of(dict(THREE_LINK, **{'twist.assume_zero': True}))
    r, r_dot = [0.3, -0.5], [0.2, 0.1]
    s = h.joints(r, r_dot, 40.0)
    check_outputs(h.model, h.wait(s), r, r_dot, np.zeros(3), s)
    xi = np.array([0.5, 0.1, -0.2])
    h.twist(xi, 41.0)
    s = h.joints(r, r_dot, 41.25)
    check_outputs(h.model, h.wait(s), r, r_dot, xi, s)
    s = h.joints(r, r_dot, 42.0)
    check_outputs(h.model, h.wait(s), r, r_dot, np.zeros(3), s)


@pytest.mark.parametrize('bad', [(NAN, 0.0, 0.0), (0.0, INF, 0.0), (0.0, 0.0, -INF)],
                         ids=['nan_x', 'inf_y', 'minus_inf_omega'])
def test_non_finite_twist_keeps_previous(graph_of, bad):
    h = graph_of(THREE_LINK)
    r, r_dot = [0.3, -0.5], [0.2, 0.1]
    xi = np.array([0.5, 0.1, -0.2])
    h.twist(xi, 50.0)
    s = h.joints(r, r_dot, 50.0)
    check_outputs(h.model, h.wait(s), r, r_dot, xi, s)
    h.probe.send_twist(bad, 50.125)
    assert h.wait_warning('body_twist'), 'no warning about the non-finite body_twist'
    s = h.joints(r, r_dot, 50.25)
    check_outputs(h.model, h.wait(s), r, r_dot, xi, s)
    h.all_finite()


def test_ignored_twist_components_warn_once(graph_of):
    h = graph_of(THREE_LINK)
    r, r_dot = [0.3, -0.5], [0.2, 0.1]
    xi = np.array([0.5, 0.1, -0.2])
    h.probe.send_twist(xi, 60.0, linear_z=0.5, angular_x=0.25)
    assert h.wait_warning('ignored'), 'no warning about the ignored twist components'
    s = h.joints(r, r_dot, 60.0)
    check_outputs(h.model, h.wait(s), r, r_dot, xi, s)
    xi2 = np.array([0.25, 0.5, 0.1])
    h.twist(xi2, 60.25, angular_y=-1.0)
    s = h.joints(r, r_dot, 60.25)
    check_outputs(h.model, h.wait(s), r, r_dot, xi2, s)
    h.spin_for(0.3)
    assert len(h.probe.warnings('ignored')) == 1, h.probe.warnings('ignored')


# -- bad joint states --------------------------------------------------------------------

BAD_JOINT_STATES = {
    # name: (names, positions, velocities, words the warning must contain)
    'position_length_mismatch': (['a1', 'a2', 'a3'], [0.1, 0.2], [0.0] * 3, ['position']),
    'velocity_length_mismatch': (['a1', 'a2', 'a3'], [0.1, 0.2, 0.3], [0.0] * 2, ['velocit']),
    'nan_position': (['a1', 'a2', 'a3'], [0.1, NAN, 0.3], [0.0] * 3, ['position', 'a2']),
    'inf_position': (['a1', 'a2', 'a3'], [-INF, 0.2, 0.3], [], ['position', 'a1']),
    'huge_velocity': (['a1', 'a2', 'a3'], [0.1, 0.2, 0.3], [0.0, 0.0, -1e101],
                      ['velocity', 'a3']),
    'inf_velocity': (['a3', 'a1'], [0.1, 0.2], [INF, 0.0], ['velocity', 'a3']),
    'duplicate_names': (['a1', 'a2', 'a3', 'a2'], [0.1, 0.2, 0.3, 0.4], [], ['duplicate', 'a2']),
    # Finite inputs whose result overflows: 2 m lever arm at 1e308 rad/s.
    'non_finite_result': (['a1', 'a2', 'a3'], [0.1, 0.2, 0.3], [1e308, 0.0, 0.0], ['finite']),
}


@pytest.mark.parametrize('case', sorted(BAD_JOINT_STATES))
def test_bad_joint_state_dropped_with_warning(graph_of, case):
    h = graph_of(FIXED_THREE)
    names, positions, velocities, words = BAD_JOINT_STATES[case]
    r, r_dot = np.array([0.5, -0.25, 1.0]), np.array([0.1, 0.2, -0.3])
    h.step(r, r_dot, 70.0)
    bad = h.probe.send_joints(names, positions, velocities, 70.125)
    assert h.wait_warning(*words), \
        f'no warning containing {words}; warnings: {h.probe.warnings()}'
    # A subset message: the joints it lacks must still hold the last good values.
    good = h.joints([0.75], [0.5], 70.25, names=['a2'])
    check_outputs(h.model, h.wait(good), [0.5, 0.75, 1.0], [0.1, 0.5, -0.3], None, good)
    h.no_output_at(bad)
    h.all_finite()


def test_distinct_bad_joint_states_each_warned(graph_of):
    h = graph_of(FIXED_THREE)
    h.step([0.5, -0.25, 1.0], [0.1, 0.2, -0.3], 70.0)
    h.probe.send_joints(['a1', 'a2', 'a3'], [0.1, 0.2], [], 70.125)
    assert h.wait_warning('position'), 'no warning about the length mismatch'
    h.probe.send_joints(['a1', 'a2', 'a3'], [0.1, 0.2, 0.3], [0.0, INF, 0.0], 70.25)
    assert h.wait_warning('velocity', 'a2'), \
        ('a second, different problem within the warning period got no warning; warnings: '
         f'{h.probe.warnings()}')


# -- runtime parameters ----------------------------------------------------------------

def set_ok(h, *parameters, atomically=False):
    """Set parameters on the node; assert success; return the results."""
    params = [Parameter(name, value=value) for name, value in parameters]
    if atomically:
        results = [h.node.set_parameters_atomically(params)]
    else:
        results = h.node.set_parameters(params)
    assert all(r.successful for r in results), [r.reason for r in results]
    return results


ACCEPTED_CHANGES = {
    # name: (base params, changes as (name, value) pairs, atomically)
    'link_lengths': (FIXED_THREE, [('chain.link_lengths', [0.5, 1.5, 0.25])], False),
    'joint_types': (FIXED_THREE, [('chain.joint_types', ['revolute', 'prismatic',
                                                         'revolute'])], False),
    'input_frame_body': (THREE_LINK, [('twist.input_frame', 'body')], False),
    'base_link': (THREE_LINK, [('chain.base_link', 'link1')], False),
    'body_frame_link': (THREE_LINK, [('body_frame.type', 'link'), ('body_frame.link', 'link3'),
                                     ('body_frame.point', 'distal')], True),
    'offset_and_name': (THREE_LINK, [('body_frame.offset', [0.5, -0.25, 0.125]),
                                     ('body_frame.name', 'beta')], True),
    'masses': (THREE_LINK, [('chain.link_masses', [1.0, 3.0, 0.5])], False),
    'frame_prefix': (THREE_LINK, [('frame_prefix', 'r2/')], False),
    'grow_chain': (FIXED_THREE, [('chain.link_names', ['a1_link', 'a2_link', 'a3_link', 'a4']),
                                 ('chain.link_lengths', [2.0, 1.0, 0.5, 0.25]),
                                 ('chain.joint_names', ['a1', 'a2', 'a3', 'a4'])], True),
    'mobile_to_fixed': (THREE_LINK, [('chain.base', 'fixed'),
                                     ('chain.joint_names', ['alpha0', 'alpha1', 'alpha2'])],
                        True),
    'fixed_to_mobile': (FIXED_THREE, [('chain.base', 'mobile'),
                                      ('chain.joint_names', ['a2', 'a3'])], True),
    'publish_frames': (THREE_LINK, [('publish.frames', ['medial', 'distal'])], False),
}


@pytest.mark.parametrize('case', sorted(ACCEPTED_CHANGES))
def test_runtime_change_applies_to_next_joint_state(graph_of, case):
    params, changes, atomically = ACCEPTED_CHANGES[case]
    params = dict(params, **{'publish.frames': ['medial']}) if case == 'publish_frames' \
        else params
    h = graph_of(params)
    rng = np.random.default_rng(sorted(ACCEPTED_CHANGES).index(case))
    r, r_dot, xi = random_state(rng, h.model)
    if h.model.mobile:
        h.twist(xi, 80.0)
    h.step(r, r_dot, 80.0, xi)
    old = h.model
    set_ok(h, *changes, atomically=atomically)
    h.use(dict(params, **dict(changes)))
    for name, value in changes:
        assert h.node.get_parameter(name).value == value or list(
            h.node.get_parameter(name).value) == value
    r, r_dot, xi = random_state(rng, h.model)
    if h.model.mobile:
        h.twist(xi, 80.25)
    outputs = h.step(r, r_dot, 80.25, xi)
    # The change must matter: the old configuration would have given other values.
    if (set(old.topics()) == set(h.model.topics()) and old.frame_ids() == h.model.frame_ids()
            and old.joint_names == h.model.joint_names):
        before = expected_core(old, r, r_dot, xi)
        assert any(np.abs(before[t] - expected_core(h.model, r, r_dot, xi)[t]).max() > 1e-6
                   for t in outputs), 'test case does not change the output'
    graph = h.probe.node
    if case == 'mobile_to_fixed':
        assert h.spin_until(lambda: graph.count_subscribers('/body_twist') == 0), \
            'a fixed chain must not subscribe to body_twist'
    if case == 'fixed_to_mobile':
        assert h.spin_until(lambda: graph.count_subscribers('/body_twist') == 1)
    if case in ('grow_chain', 'publish_frames'):
        wanted = {'/' + t for t in h.model.topics()}
        assert h.spin_until(lambda: wanted <= {
            n for n, _ in graph.get_topic_names_and_types()}), 'new output topics missing'


def test_publish_frames_removes_topics(graph_of):
    h = graph_of(THREE_LINK)
    set_ok(h, ('publish.frames', ['distal']))
    graph = h.probe.node

    def published():
        return {n for n in ('/link_twists/link2', '/link_twists/link2_proximal',
                            '/link_twists/link2_distal')
                if any(i.node_name == 'planar_kinematics'
                       for i in graph.get_publishers_info_by_topic(n))}
    assert h.spin_until(lambda: published() == {'/link_twists/link2_distal'}), \
        published()


REJECTED_CHANGES = {
    # name: (changes, words the reason must contain)
    'lengths_count': ([('chain.link_lengths', [1.0, 2.0])], ['chain.link_lengths']),
    'lengths_negative': ([('chain.link_lengths', [1.0, -1.0, 1.0])], ['chain.link_lengths']),
    'lengths_nan': ([('chain.link_lengths', [1.0, NAN, 1.0])], ['chain.link_lengths']),
    'lengths_scalar': ([('chain.link_lengths', 1.0)], ['chain.link_lengths']),
    'joint_names_count': ([('chain.joint_names', ['a1', 'a2'])], ['chain.joint_names']),
    'joint_type': ([('chain.joint_types', ['revolute', 'hinge', 'revolute'])],
                   ['chain.joint_types']),
    'base_enum': ([('chain.base', 'floating')], ['chain.base']),
    'base_pose_inf': ([('chain.base_pose', [0.0, INF, 0.0])], ['chain.base_pose']),
    'body_type_enum': ([('body_frame.type', 'tip')], ['body_frame.type']),
    'body_link_missing': ([('body_frame.link', 'nope')], ['body_frame.link']),
    'body_point_enum': ([('body_frame.point', 'tip')], ['body_frame.point']),
    'offset_nan': ([('body_frame.offset', [0.0, 0.0, NAN])], ['body_frame.offset']),
    'body_name_empty': ([('body_frame.name', '')], ['body_frame.name']),
    'input_frame_enum': ([('twist.input_frame', 'world')], ['twist.input_frame']),
    'timeout_negative': ([('twist.timeout', -1.0)], ['twist.timeout']),
    'timeout_inf': ([('twist.timeout', INF)], ['twist.timeout']),
    'frames_enum': ([('publish.frames', ['medial', 'tip'])], ['publish.frames']),
    'estimator_enum': ([('joint_states.velocity_estimator', 'kalman')],
                       ['joint_states.velocity_estimator', 'adaptive_kalman']),
    'link_names_not_a_topic': ([('chain.link_names', ['a-1', 'a-2', 'a-3']),
                                ('body_frame.link', 'a-3')], ['chain.link_names']),
    'atomic_inconsistent': ([('chain.link_names', ['a1_link', 'a2_link', 'a3_link', 'a4']),
                             ('chain.joint_names', ['a1', 'a2', 'a3', 'a4'])],
                            ['chain.link_lengths']),
}


def _body_twist_types(h):
    """Return the types body_twist is subscribed with (graph introspection of the probe)."""
    return [info.topic_type for info in h.probe.node.get_subscriptions_info_by_topic('body_twist')]


def _switch_twist_covariance(h, params, on):
    """Set twist.covariance; check body_twist's new type; give the probe a publisher of it."""
    # One process is one DDS participant: the probe drops its publisher of the old type.
    msg_type = TwistWithCovarianceStamped if on else TwistStamped
    h.probe.node.destroy_publisher(h.probe.twist_pub)
    set_ok(h, ('twist.covariance', on))
    wanted = [f'geometry_msgs/msg/{msg_type.__name__}']
    assert h.spin_until(lambda: _body_twist_types(h) == wanted), \
        f'body_twist subscribed as {_body_twist_types(h)} after twist.covariance {on}'
    h.probe.twist_pub = h.probe.node.create_publisher(msg_type, 'body_twist', RELIABLE)
    h.use(dict(params, **{'twist.covariance': on}))


def test_switching_twist_covariance_resubscribes_body_twist_with_its_type(graph_of):
    # twist.covariance changes body_twist's type: the node must subscribe again, or a
    # TwistWithCovarianceStamped never matches (and back: a TwistStamped never does).
    params = dict(THREE_LINK, **{'publish.frames': ['medial'], 'twist.input_frame': 'body'})
    h = graph_of(params)
    probe = h.probe.node
    rng = np.random.default_rng(25)
    r, r_dot, xi = random_state(rng, h.model)
    h.twist(xi, 80.0)
    h.step(r, r_dot, 80.0, xi)
    received = []
    probe.create_subscription(TwistWithCovarianceStamped, 'body_frame/twist_cov',
                              received.append, RELIABLE)
    _switch_twist_covariance(h, params, True)
    assert h.spin_until(lambda: probe.count_publishers('body_frame/twist_cov') > 0)
    r, r_dot, xi = random_state(rng, h.model)
    h.twist(xi, 81.0, covariance=np.diag([0.01, 0.02, 1e3, 1e3, 1e3, 0.03]).ravel())
    h.step(r, r_dot, 81.0, xi)
    assert h.spin_until(lambda: received)
    # Beta's velocity is the input (twist.input_frame body): so is its covariance.
    planar = np.array(received[-1].twist.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
    np.testing.assert_array_equal(planar, np.diag([0.01, 0.02, 0.03]))
    _switch_twist_covariance(h, params, False)
    r, r_dot, xi = random_state(rng, h.model)
    h.twist(xi, 82.0)
    h.step(r, r_dot, 82.0, xi)


@pytest.mark.parametrize('case', sorted(REJECTED_CHANGES))
def test_runtime_change_rejected(graph_of, case):
    h = graph_of(FIXED_THREE)
    changes, words = REJECTED_CHANGES[case]
    r, r_dot = np.array([0.5, -0.25, 1.0]), np.array([0.1, 0.2, -0.3])
    h.step(r, r_dot, 90.0)
    before = {name: h.node.get_parameter(name).value for name, _ in changes}
    params = [Parameter(name, value=value) for name, value in changes]
    try:
        if len(params) > 1:
            results = [h.node.set_parameters_atomically(params)]
        else:
            results = h.node.set_parameters(params)
    except Exception as error:
        pytest.fail(f'set_parameters raised {error!r} instead of returning successful=False')
    assert [r.successful for r in results] == [False], results
    reason = results[0].reason
    for word in words:
        assert word in reason, f'reason {reason!r} does not name {word}'
    for name, value in before.items():
        assert h.node.get_parameter(name).value == value or list(
            h.node.get_parameter(name).value) == list(value)
    h.step(r + 0.25, r_dot, 90.25)


def test_unsetting_optional_parameter_keeps_node_configurable(graph_of):
    h = graph_of(dict(THREE_LINK, **{'chain.link_masses': [1.0, 2.0, 3.0]}))
    try:
        h.node.set_parameters([Parameter('chain.link_masses', Parameter.Type.NOT_SET)])
        results = h.node.set_parameters([Parameter('twist.timeout', value=1.5)])
    except Exception as error:
        pytest.fail(f'set_parameters raised {error!r} after chain.link_masses was unset')
    assert [r.successful for r in results] == [True], results

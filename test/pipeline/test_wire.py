"""
The CDR wire form (planar_kinematics.pipeline.wire) against two serializers it does not use.

Every expected value comes from rclpy's serializer (the typesupport the node's
middleware runs) or from rosbags' (an independent pure-Python CDR), never from
wire.py itself: the reader must give what ``deserialize_message`` gives, the
writer bytes that both read back as the message meant, and rosbags' bytes
exactly (it writes zero padding, as wire.py does).
"""

import struct

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from hypothesis import given, settings, strategies as st
import numpy as np
from planar_kinematics.pipeline import wire
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import get_typestore, Stores
from sensor_msgs.msg import JointState

ROSBAGS = get_typestore(Stores.ROS2_JAZZY)
names = st.lists(st.text(max_size=9).filter(lambda s: '\0' not in s), max_size=7)
floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


def _joint_state(sec, nanosec, frame_id, name, position, velocity, effort):
    msg = JointState()
    msg.header.stamp = Time(sec=sec, nanosec=nanosec)
    msg.header.frame_id = frame_id
    msg.name, msg.position, msg.velocity, msg.effort = name, position, velocity, effort
    return msg


def _same(a, b):
    """Whether two float sequences are equal bit for bit (NaN included)."""
    return [struct.pack('<d', v) for v in a] == [struct.pack('<d', v) for v in b]


@st.composite
def joint_states(draw):
    name = draw(names)
    n = len(name)
    # The three sequences empty or not in every combination, one also of another length.
    sizes = st.sampled_from([0, n, n + 1])
    return _joint_state(draw(st.integers(-2**31, 2**31 - 1)), draw(st.integers(0, 999_999_999)),
                        draw(st.text(max_size=9).filter(lambda s: '\0' not in s)), name,
                        [draw(floats) for _ in range(draw(sizes))],
                        [draw(floats) for _ in range(draw(sizes))],
                        [draw(floats) for _ in range(draw(sizes))])


@settings(max_examples=300, deadline=None)
@given(joint_states())
def test_the_reader_gives_what_rclpy_deserializes(msg):
    data = serialize_message(msg)
    fields = wire.JointStateReader().read(data)
    expected = deserialize_message(data, JointState)
    assert (fields.sec, fields.nanosec) == (expected.header.stamp.sec,
                                            expected.header.stamp.nanosec)
    assert fields.name == tuple(expected.name)
    assert _same(fields.position, expected.position)
    assert _same(fields.velocity, expected.velocity)


@settings(max_examples=100, deadline=None)
@given(joint_states())
def test_the_reader_reads_big_endian_cdr_as_rosbags_writes_it(msg):
    types = ROSBAGS.types
    bag_msg = types['sensor_msgs/msg/JointState'](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=msg.header.stamp.sec,
                                                       nanosec=msg.header.stamp.nanosec),
            frame_id=msg.header.frame_id),
        name=list(msg.name), position=np.array(msg.position, dtype=np.float64),
        velocity=np.array(msg.velocity, dtype=np.float64),
        effort=np.array(msg.effort, dtype=np.float64))
    data = bytes(ROSBAGS.serialize_cdr(bag_msg, 'sensor_msgs/msg/JointState',
                                       little_endian=False))
    assert data[:2] == b'\x00\x00'
    fields = wire.JointStateReader().read(data)
    assert (fields.sec, fields.nanosec) == (msg.header.stamp.sec, msg.header.stamp.nanosec)
    assert fields.name == tuple(msg.name)
    assert _same(fields.position, msg.position) and _same(fields.velocity, msg.velocity)


def test_a_stream_reuses_its_names_and_sees_every_change():
    reader = wire.JointStateReader()
    stream = [['j1', 'j2', 'j3'], ['j1', 'j2', 'j3'], ['j1', 'j2', 'j4'],   # one letter
              ['j1', 'j2'], ['j1', 'j2', 'j3', 'j5'], ['j1', 'j2', 'j3'],   # fewer, more
              ['j2', 'j1', 'j3'], ['é', 'j2', 'j3'], []]                   # order, UTF-8, none
    previous = None
    for k, name in enumerate(stream):
        msg = _joint_state(k, 0, 'base', name, [0.5 * k] * len(name), [], [])
        fields = reader.read(serialize_message(msg))
        assert fields.name == tuple(name) and fields.sec == k
        assert list(fields.position) == [0.5 * k] * len(name) and fields.velocity == ()
        if previous is not None and name == previous[0]:
            assert fields.name is previous[1]   # not decoded again
        previous = (name, fields.name)


def test_what_it_does_not_expect_is_none_not_an_exception():
    reader = wire.JointStateReader()
    data = serialize_message(_joint_state(1, 2, 'base', ['a', 'b'], [1.0, 2.0], [3.0, 4.0], []))
    assert reader.read(data) is not None
    for cut in range(len(data) - 8):   # truncated anywhere before its last sequence ends
        assert reader.read(data[:cut]) is None, cut
    assert reader.read(b'\x00\x07' + data[2:]) is None   # XCDR2: another layout
    assert reader.read(data[:12] + struct.pack('<I', 10**6) + data[16:]) is None  # frame id
    assert reader.read(b'') is None


@given(st.text(max_size=12).filter(lambda s: '\0' not in s), st.integers(-2**31, 2**31 - 1),
       st.integers(0, 999_999_999), st.tuples(floats, floats, floats))
@settings(max_examples=200, deadline=None)
def test_the_twist_writer_writes_rosbags_bytes_that_rclpy_reads(frame_id, sec, nanosec, xi):
    data = wire.TwistStamped(frame_id).serialize(wire.stamp(sec, nanosec), xi)
    types = ROSBAGS.types
    vector = types['geometry_msgs/msg/Vector3']
    expected = ROSBAGS.serialize_cdr(types['geometry_msgs/msg/TwistStamped'](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=frame_id),
        twist=types['geometry_msgs/msg/Twist'](linear=vector(x=xi[0], y=xi[1], z=0.0),
                                               angular=vector(x=0.0, y=0.0, z=xi[2]))),
        'geometry_msgs/msg/TwistStamped')
    assert data == bytes(expected)
    msg = deserialize_message(data, TwistStamped)
    assert msg.header.frame_id == frame_id
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (sec, nanosec)
    assert _same([msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z], xi)
    assert [msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y] == [0.0] * 3
    reference = TwistStamped()
    reference.header.frame_id = frame_id
    assert len(data) == len(serialize_message(reference))


@given(st.text(max_size=12).filter(lambda s: '\0' not in s), st.integers(-2**31, 2**31 - 1),
       st.integers(0, 999_999_999), st.lists(floats, min_size=6, max_size=6),
       st.lists(floats, min_size=36, max_size=36), st.booleans())
@settings(max_examples=200, deadline=None)
def test_the_twist_reader_gives_what_rclpy_deserializes(frame_id, sec, nanosec, twist, sigma,
                                                        with_covariance):
    msg = TwistWithCovarianceStamped() if with_covariance else TwistStamped()
    msg.header.stamp = Time(sec=sec, nanosec=nanosec)
    msg.header.frame_id = frame_id
    inner = msg.twist.twist if with_covariance else msg.twist
    (inner.linear.x, inner.linear.y, inner.linear.z,
     inner.angular.x, inner.angular.y, inner.angular.z) = twist
    if with_covariance:
        msg.twist.covariance = sigma
    data = serialize_message(msg)
    fields = wire.read_twist(data, with_covariance)
    back = deserialize_message(data, type(msg))
    inner = back.twist.twist if with_covariance else back.twist
    assert (fields.sec, fields.nanosec) == (back.header.stamp.sec, back.header.stamp.nanosec)
    assert _same(fields.twist, [inner.linear.x, inner.linear.y, inner.linear.z,
                                inner.angular.x, inner.angular.y, inner.angular.z])
    if with_covariance:
        assert _same(fields.covariance, back.twist.covariance)
    else:
        assert fields.covariance is None
    for cut in (0, 15, len(data) - 1):
        assert wire.read_twist(data[:cut], with_covariance) is None
    assert wire.read_twist(b'\x00\x07' + data[2:], with_covariance) is None

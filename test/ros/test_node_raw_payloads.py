"""
Raw bytes on every input of the real node: no message silences it.

Any publisher can send any bytes (rclpy's ``publish`` sends bytes as the
serialized message).  The node runs as a subprocess, as on a robot: a 0-byte
payload reaches another process's reliable subscription as a stall of its
publisher's whole stream (Fast DDS drops the sample and the reader waits for it:
see :class:`planar_kinematics.pipeline.runtime.health.StallWatch`), which a publisher in
the node's own process never shows, since Fast DDS delivers it intra-process.

- The empty payload: on reliable joint_states and body_twist (``odometry.enabled``)
  the next valid messages from the same publisher are answered exactly, and
  /diagnostics says the input was subscribed again.
- The fuzz: seeded hostile payloads (:func:`support.fuzz.raw_payloads`) on
  joint_states, body_twist and robot_description, under each QoS the node chooses
  (joint_states and body_twist best effort, and reliable with odometry;
  robot_description reliable and transient local).  After each one a valid
  message is answered exactly (the core and finite differences, support.oracles),
  and /diagnostics counts every message that arrived once, by outcome.
"""

import math
import re
import time

from geometry_msgs.msg import TwistStamped
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from rosbags.typesys import get_typestore, Stores
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from support.fuzz import raw_payloads
from support.harness import LATCHED, node_args, stamp_msg
from support.model import model
from support.oracles import expected_core, expected_fd, FD_TOLERANCE, twist_of
from support.urdf_builders import LENGTHS, MASSES, snake

pytestmark = pytest.mark.ros

N = len(LENGTHS)
JOINTS = [f'snake/joint_{k + 1}' for k in range(N - 1)]
# The URDF's chain as parameters (support.model), and the node's: its body frame is the
# proximal frame of link 3, whose twist the test checks on body_frame/twist.
CHAIN = {'chain.link_names': [f'snake/link_{i + 1}' for i in range(N)],
         'chain.link_lengths': list(LENGTHS), 'chain.link_masses': list(MASSES),
         'chain.joint_names': JOINTS, 'body_frame.type': 'link',
         'body_frame.link': 'snake/link_3', 'body_frame.point': 'proximal'}
NODE = {'chain.description': 'urdf', 'body_frame.type': 'link',
        'body_frame.link': 'snake/link_3', 'body_frame.point': 'proximal'}
QOS = {'best_effort': {}, 'reliable': {'odometry.enabled': True}}
XI = (0.25, -0.125, 0.5)   # every valid round's twist: the answer never depends on order
# Valid rounds are stamped 1000.375 s + 10 s k; the hostile payloads' originals 1 s.  No
# 1 to 3 flipped bits of the latter come within twist.timeout (0.5 s) of the former, so
# that a hostile twist can never be the fresh twist of a valid joint state.
FIRST_ROUND = 1000.375
ROUND = 10.0
HOSTILE = 1.0
ANSWER_TIMEOUT = 10.0      # s: a stall is over after about joint_states.timeout + 0.2 s
TOPIC = 'body_frame/twist'
JOINT_FIELDS = ['string', 'strings', 'doubles', 'doubles', 'doubles']


def joint_state(t, r, r_dot, names=JOINTS):
    """Return a JointState stamped t."""
    return JointState(header=_header(t), name=list(names), position=[float(v) for v in r],
                      velocity=[float(v) for v in r_dot])


def twist(t, xi=XI):
    """Return a TwistStamped stamped t."""
    msg = TwistStamped(header=_header(t))
    msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z = (float(v) for v in xi)
    return msg


def _header(t):
    msg = JointState()
    msg.header.stamp = stamp_msg(t)
    msg.header.frame_id = 'fuzz'
    return msg.header


def big_endian(t, r=None, r_dot=None, xi=None):
    """Return a JointState (r, r_dot) or TwistStamped (xi) as CDR big endian, by rosbags."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    types = typestore.types
    sec = int(math.floor(t))
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=int((t - sec) * 1e9)),
        frame_id='fuzz')
    if xi is None:
        msg = types['sensor_msgs/msg/JointState'](
            header=header, name=list(JOINTS), position=np.array(r, dtype=float),
            velocity=np.array(r_dot, dtype=float), effort=np.array([], dtype=float))
        typename = 'sensor_msgs/msg/JointState'
    else:
        vector = types['geometry_msgs/msg/Vector3']
        msg = types['geometry_msgs/msg/TwistStamped'](
            header=header, twist=types['geometry_msgs/msg/Twist'](
                linear=vector(x=xi[0], y=xi[1], z=0.0), angular=vector(x=0.0, y=0.0, z=xi[2])))
        typename = 'geometry_msgs/msg/TwistStamped'
    return bytes(typestore.serialize_cdr(msg, typename, little_endian=False))


class Fuzzer:
    """
    The fuzz's bookkeeping on a Graph without a node (the node is a process).

    What was sent, empty or answered, the rounds' stamps and the URDF's variants;
    the graph's probe publishes the inputs and records body_frame/twist and
    /diagnostics.
    """

    def __init__(self, graph, process):
        self.process = process
        self.graph = graph
        self.model = model(CHAIN)
        self.probe = graph.probe
        self.round = FIRST_ROUND
        self.variant = 0
        self.sent = {'joint_states': 0, 'body_twist': 0, 'robot_description': 0}
        self.empty = dict.fromkeys(self.sent, 0)
        self.answered = 0
        self.publish_description()
        assert graph.spin_until(lambda: self.probe.matched() or not process.alive(), 20.0), \
            process.output()

    def publish(self, topic, data):
        """Publish one message or raw payload on an input, counting it."""
        publisher = {'joint_states': self.probe.joint_pub, 'body_twist': self.probe.twist_pub,
                     'robot_description': self.graph.publisher('robot_description', String,
                                                               LATCHED)}[topic]
        publisher.publish(data)
        self.sent[topic] += 1
        self.empty[topic] += isinstance(data, bytes) and not data

    def publish_description(self):
        """Publish the URDF again, its text changed by a comment only: the same chain."""
        self.variant += 1
        self.publish('robot_description', String(
            data=snake() + f'\n<!-- variant {self.variant} -->'))

    def answer(self, rng, big=False, context=''):
        """
        Send valid rounds (twist, then joint state, a new stamp each) until one is answered.

        Assert the answer against the core and finite differences of the URDF's chain.

        :param big: send them as CDR big endian (rosbags' serializer), not rclpy's messages
        """
        r = rng.uniform(-1.0, 1.0, N - 1)
        r_dot = rng.uniform(-1.0, 1.0, N - 1)
        deadline = time.monotonic() + ANSWER_TIMEOUT
        while time.monotonic() < deadline and self.process.alive():
            self.round += ROUND
            stamp = stamp_msg(self.round)
            if big:
                self.publish('body_twist', big_endian(self.round, xi=XI))
                self.publish('joint_states', big_endian(self.round, r, r_dot))
            else:
                self.publish('body_twist', twist(self.round))
                self.publish('joint_states', joint_state(self.round, r, r_dot))
            if self.graph.spin_until(lambda: self.probe.outputs_at(stamp), 0.3):
                got = twist_of(self.probe.outputs_at(stamp)[TOPIC])
                core = expected_core(self.model, r, r_dot, XI)[TOPIC]
                fd = expected_fd(self.model, r, r_dot, XI)[TOPIC]
                np.testing.assert_allclose(got, core, rtol=0, atol=1e-9, err_msg=context)
                np.testing.assert_allclose(got, fd, rtol=FD_TOLERANCE, atol=FD_TOLERANCE,
                                           err_msg=context)
                self.answered += 1
                self.probe.received[TOPIC].clear()
                return
        pytest.fail(f'no answer within {ANSWER_TIMEOUT} s after {context}:\n'
                    f'{self.process.output()[-3000:]}')

    def status(self, predicate, timeout=5.0):
        """Spin until a /diagnostics report's values satisfy predicate; return them."""
        def found():
            return [values for values in self.graph.diagnostics() if predicate(values)]
        assert self.graph.spin_until(found, timeout), self.graph.diagnostics()[-1:]
        return found()[-1]


@pytest.fixture
def fuzzer(graph_of):
    """Return a factory of :class:`Fuzzer` talking to a node process (graphs torn down after)."""
    return lambda process: Fuzzer(graph_of(start=False, topics=[TOPIC], name='fuzz_probe'),
                                  process)


def counts(values, topic, outcomes):
    """Return (received, the sum of the outcomes) of one input from /diagnostics values."""
    return int(values[f'{topic} received']), sum(int(values[f'{topic} {o}']) for o in outcomes)


OUTCOMES = {'joint_states': ('answered', 'ignored', 'dropped'),
            'body_twist': ('taken', 'dropped'),
            'robot_description': ('accepted', 'refused', 'ignored')}


def assert_outcomes_add_up(f):
    """Assert /diagnostics' outcomes add up to what arrived, and that to what was sent."""
    descriptions = f.sent['robot_description'] - f.empty['robot_description']

    def settled(values):   # a report made after the last answer and description
        return (int(values['joint_states answered']) >= f.answered
                and int(values['robot_description received']) == descriptions)
    values = f.status(settled)
    for topic, outcomes in OUTCOMES.items():
        received, outcome_sum = counts(values, topic, outcomes)
        assert received == outcome_sum, (topic, values)
        # 0 bytes never reach another process; every other message does, but those
        # a stalled stream held back, or that a best-effort one lost.
        assert received <= f.sent[topic] - f.empty[topic], (topic, values, f.sent)
    dropped = sum(int(v) for k, v in values.items() if k.startswith('dropped: '))
    assert dropped == int(values['joint_states dropped']) + int(values['body_twist dropped'])
    return values


def test_an_empty_payload_on_reliable_inputs_does_not_silence_the_node(node_process, fuzzer):
    # With odometry on, one 0-byte payload on joint_states and the node answered
    # nothing more from that publisher, logged nothing, and kept running.
    process = node_process(*node_args({**NODE, **QOS['reliable']}))
    f = fuzzer(process)
    rng = np.random.default_rng(26)
    f.answer(rng, context='the start')
    for topic in ('joint_states', 'body_twist'):
        f.publish(topic, b'')
        f.answer(rng, context=f'an empty payload on {topic}')
        f.answer(rng, context=f'an empty payload on {topic}, then one answer')
    values = assert_outcomes_add_up(f)
    assert values['joint_states subscribed again'] == '1', values
    assert values['body_twist subscribed again'] == '1', values
    log = process.output()
    assert re.search(r'joint_states: heard on the topic but nothing reached the reliable '
                     r'subscription for \d+\.\d s from its 1 publisher\(s\): subscribed again',
                     log), log
    assert 'Traceback' not in log and process.alive()


def joint_payloads(rng, t):
    """Return [(kind, bytes)] of hostile joint_states, from valid ones stamped t."""
    valid = serialize_message(joint_state(t, [0.1, -0.2, 0.3, -0.4], [0.5, 0.6, -0.7, 0.8]))
    special = [
        ('NaN position', serialize_message(joint_state(t, [math.nan, 0.0, 0.0, 0.0],
                                                       [0.0] * 4))),
        ('invalid UTF-8 in a name', valid.replace(b'snake/joint_2', b'snake/joint\xff\xfe')),
        ('other names only', serialize_message(joint_state(t, [0.0], [0.0], ['gripper']))),
        ('big-endian CDR', big_endian(t, [0.1] * 4, [0.2] * 4)),
    ]
    return raw_payloads(rng, valid, JOINT_FIELDS, truncated=25, flipped=30, random=12) + special


def twist_payloads(rng, t):
    """Return [(kind, bytes)] of hostile body_twists, from valid ones stamped t."""
    valid = serialize_message(twist(t, (0.3, 0.2, -0.1)))
    special = [('NaN twist', serialize_message(twist(t, (math.nan, 0.0, 0.0)))),
               ('big-endian CDR', big_endian(t, xi=(0.3, 0.2, -0.1)))]
    return raw_payloads(rng, valid, ['string'], truncated=15, flipped=20, random=8) + special


def description_payloads(rng):
    """Return [(kind, bytes)] of hostile robot_descriptions (the URDF's length and header)."""
    valid = serialize_message(String(data=snake()))
    special = [
        ('not a URDF', serialize_message(String(data='hello'))),
        ('invalid UTF-8', valid.replace(b'<robot', b'<rob\xff\xfe', 1)),
        ('a tree', serialize_message(String(data=snake().replace(
            'parent link="snake/link_3"', 'parent link="snake/link_1"')))),
    ]
    # Bits flipped in the URDF's text could make another valid chain: only in its first
    # 8 bytes (the encapsulation and the length) and its XML declaration.
    return raw_payloads(rng, valid, ['string'], stamp=False, truncated=8, flipped=10,
                        random=6, flip_within=24) + special


@pytest.mark.parametrize('qos', sorted(QOS))
def test_hostile_payloads_on_every_input_are_survived_and_counted(node_process, fuzzer, qos):
    process = node_process(*node_args({**NODE, **QOS[qos]}))
    f = fuzzer(process)
    rng = np.random.default_rng(2026)
    f.answer(rng, context='the start')
    start = time.monotonic()
    plan = ([('joint_states', kind, data) for kind, data in joint_payloads(rng, HOSTILE)]
            + [('body_twist', kind, data) for kind, data in twist_payloads(rng, HOSTILE)]
            + [('robot_description', kind, data) for kind, data in description_payloads(rng)])
    for k in rng.permutation(len(plan)):
        topic, kind, data = plan[k]
        f.publish(topic, data)
        if topic == 'robot_description':
            f.graph.spin_for(0.02)
            f.publish_description()
        f.answer(rng, context=f'{kind} ({len(data)} bytes) on {topic}')
    elapsed = time.monotonic() - start
    f.answer(rng, big=True, context='valid rounds in big-endian CDR')
    values = assert_outcomes_add_up(f)
    # Best effort loses no message here (one at a time), reliable none at all but those
    # a stall held back.
    print(f'{qos}: {len(plan)} hostile payloads in {elapsed:.1f} s; /diagnostics: '
          + ', '.join(f'{k} {v}' for k, v in values.items() if ' received' in k))
    log = process.output()
    assert 'Traceback' not in log and process.alive(), log

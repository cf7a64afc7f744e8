"""
The node's raw subscriptions (inputs, robot_description), stall watch, and reading bytes.

:class:`Inputs` subscribes joint_states and body_twist serialized, with the QoS
of :mod:`planar_kinematics.ros.qos` (overridable), warns on an incompatible
publisher, and for a reliable (lossless) input wires the
:class:`~planar_kinematics.pipeline.runtime.health.StallWatch`: a best-effort listener
while the input is silent, a new subscription when it stalled.
:func:`joint_state_fields` and :func:`twist_fields` read the bytes with
:mod:`planar_kinematics.pipeline.wire`, and with rclpy for any other layout.
"""

import functools
import time

from geometry_msgs.msg import TwistWithCovarianceStamped
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.runtime.health import LISTEN, StallWatch, SUBSCRIBE_AGAIN
from planar_kinematics.pipeline.runtime.manager import wants_description
from planar_kinematics.ros.qos import check_overrides, incompatible_qos_text, input_qos
from planar_kinematics.ros.runtime import parameter_overrides
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile,
                       QoSReliabilityPolicy)
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String

TOPICS = ('joint_states', 'body_twist')
# As robot_state_publisher publishes robot_description: latched for late joiners.
DESCRIPTION_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                             reliability=QoSReliabilityPolicy.RELIABLE,
                             durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)


class Inputs:
    """
    The subscriptions of joint_states and body_twist, and their stall watches.

    :param callbacks: {topic: callback} of joint_states, body_twist (which takes the message
        type first) and robot_description
    :param lossless: the inputs subscribed reliable (chosen once, at start-up)
    :param warn: the node's throttled warning, (kind, text)
    :raises ConfigError: for a QoS override rclpy cannot take (:func:`check_overrides`)
    """

    def __init__(self, node, health, lossless, callbacks, warn):
        check_overrides(parameter_overrides(node))   # before any subscription reads them
        self._node = node
        self._health = health
        self.lossless = lossless
        self._callbacks = callbacks
        self._warn = warn
        self._qos = {topic: input_qos(topic in lossless) for topic in TOPICS}
        self.subscriptions = dict.fromkeys(TOPICS)
        self._watches = {}         # reliable input -> its StallWatch (health.py)
        self.listeners = {}        # reliable input -> its best-effort listener while silent
        self._description = None

    def description(self, values):
        """Subscribe to robot_description with chain.description urdf, else unsubscribe."""
        wanted = wants_description(values)
        if wanted and self._description is None:
            self._description = self._node.create_subscription(
                String, 'robot_description', self._callbacks['robot_description'],
                DESCRIPTION_QOS, raw=True)
        elif not wanted and self._description is not None:
            self._node.destroy_subscription(self._description)
            self._description = None

    def subscribe(self, topic, msg_type):
        """Subscribe an input with its QoS (ros/qos.py), overridable, warning on a mismatch."""
        def incompatible(_):
            self._warn(f'qos/{topic}', incompatible_qos_text(topic, subscription.qos_profile))
        callback = self._callbacks[topic]
        if topic == 'body_twist':
            # The type goes with the subscription: bytes it queued before a change that
            # replaced it are still read as what they are.
            callback = functools.partial(callback, msg_type)
        subscription = self._node.create_subscription(
            msg_type, topic, callback, self._qos[topic],
            qos_overriding_options=QoSOverridingOptions.with_default_policies(),
            event_callbacks=SubscriptionEventCallbacks(incompatible_qos=incompatible), raw=True)
        if topic in self.lossless:
            if topic in self.listeners:   # the previous subscription's
                self._node.destroy_subscription(self.listeners.pop(topic))
            self._watches[topic] = StallWatch(time.monotonic(), self._timeout(topic))
        self.subscriptions[topic] = subscription
        return subscription

    def body_twist(self, msg_type):
        """Subscribe body_twist as msg_type (None: not at all), replacing one of another type."""
        subscription = self.subscriptions['body_twist']
        if subscription is not None and subscription.msg_type is not msg_type:
            self._node.destroy_subscription(subscription)
            self.subscriptions['body_twist'] = None
        if msg_type is not None and self.subscriptions['body_twist'] is None:
            self.subscribe('body_twist', msg_type)

    def _timeout(self, topic):
        return (self._health.joint_timeout if topic == 'joint_states'
                else self._health.twist_timeout)

    def check(self):
        """Listen to a silent reliable input; subscribe it again if stalled (health.py)."""
        now = time.monotonic()
        for topic, last in (('joint_states', self._health.last_joint_state),
                            ('body_twist', self._health.last_body_twist_arrival)):
            subscription, watch = self.subscriptions[topic], self._watches.get(topic)
            if subscription is None and topic in self.listeners:   # body_twist not wanted
                self._node.destroy_subscription(self.listeners.pop(topic))
            if subscription is None or watch is None:
                continue
            listener = self.listeners.get(topic)
            action = watch.check(now, last, subscription.get_publisher_count(),
                                 0 if listener is None else listener.get_publisher_count(),
                                 self._timeout(topic))
            if action == LISTEN:
                self.listeners[topic] = self._node.create_subscription(
                    subscription.msg_type, topic, lambda _, watch=watch: watch.listened(
                        time.monotonic()), qos_profile_sensor_data, raw=True)
            elif action is not None:
                self._node.destroy_subscription(self.listeners.pop(topic))
            if action == SUBSCRIBE_AGAIN:
                self._subscribe_again(topic, subscription, last)

    def _subscribe_again(self, topic, subscription, last):
        """Replace a stalled reliable input's subscription by a new one, with a warning."""
        publishers = subscription.get_publisher_count()
        self._node.destroy_subscription(subscription)
        self.subscribe(topic, subscription.msg_type)
        self._health.resubscribed[topic] += 1
        silent = 'ever' if last is None else f'for {time.monotonic() - last:.1f} s'
        self._warn(f'stalled/{topic}', (
            f'{topic}: heard on the topic but nothing reached the reliable subscription '
            f'{silent} from its {publishers} publisher(s): subscribed again (a reliable stream '
            'stalls behind a message DDS cannot deliver, e.g. one of 0 bytes)'))


def deserialize(data, msg_type, topic, count, warn):
    """
    Return the message of serialized bytes, or None (warned, counted) if they are none.

    :param count: the Health method counting a message of the topic, with a drop kind
    :param warn: the node's throttled warning, (kind, text)
    """
    try:
        return deserialize_message(data, msg_type)
    except Exception as error:   # rclpy raises RMWError (Fast CDR's), others other kinds
        text = (f'a message of {len(data)} bytes is not a '
                f'{msg_type.__module__.split(".")[0]}/{msg_type.__name__} '
                f'({str(error).splitlines()[0]})')
        count(time.monotonic(), f'{topic}/undecodable', reason=text)
        warn(f'{topic}/undecodable', f'{topic}: {text}; dropped')
        return None


def joint_state_fields(reader, data, health, warn):
    """Return the :data:`~planar_kinematics.pipeline.wire.JointStateFields` of bytes, or None."""
    fields = reader.read(data)
    if fields is not None:
        return fields
    # Not the layout wire.py reads (another encapsulation): rclpy's way.
    msg = deserialize(data, JointState, 'joint_states', health.joint_state, warn)
    if msg is None:
        return None
    return wire.JointStateFields(msg.header.stamp.sec, msg.header.stamp.nanosec, msg.name,
                                 msg.position, msg.velocity)


def twist_fields(msg_type, data, health, warn):
    """Return the :data:`~planar_kinematics.pipeline.wire.TwistFields` of bytes, or None."""
    covariant = msg_type is TwistWithCovarianceStamped
    fields = wire.read_twist(data, covariant)
    if fields is not None:
        return fields
    # Not the layout wire.py reads (another encapsulation): rclpy's way.
    msg = deserialize(data, msg_type, 'body_twist', health.body_twist, warn)
    if msg is None:
        return None
    twist, covariance = msg.twist, None
    if covariant:
        twist, covariance = twist.twist, list(twist.covariance)
    linear, angular = twist.linear, twist.angular
    return wire.TwistFields(msg.header.stamp.sec, msg.header.stamp.nanosec,
                            (linear.x, linear.y, linear.z, angular.x, angular.y, angular.z),
                            covariance)

"""The demo's recorder: a node that writes the topics it is given into a rosbag2, as received."""

import importlib

from geometry_msgs.msg import TwistStamped
from planar_kinematics.offline import bags
from rclpy.node import Node
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import WriterError
from sensor_msgs.msg import JointState

RECORD_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
IGNORED_TOPICS = ('/rosout', '/parameter_events')


class Recorder(Node):
    """Writes every message of the topics it is given, as received (raw CDR), into a rosbag2."""

    def __init__(self, writer, **kwargs):
        """
        Record into ``writer``; add topics with :meth:`record`.

        :param writer: an open :class:`rosbags.rosbag2.Writer`
        """
        super().__init__('planar_kinematics_demo', **kwargs)
        self.writer = writer
        self.latest = {}
        self.counts = {}
        self.subscriptions_by_topic = {}
        self.first_joint_state = None
        self.first_stamp = None   # s: header stamp of the first joint state

    def record(self, topic, type_name):
        """
        Subscribe to ``topic`` of ROS type ``type_name`` (e.g. sensor_msgs/msg/JointState).

        :return: False when the type is unknown here (not recorded)
        """
        if topic in self.counts:
            return True
        package, _, name = type_name.split('/')
        try:
            message_type = getattr(importlib.import_module(f'{package}.msg'), name)
            connection = bags.add_connection(self.writer, topic, type_name)
        except (ImportError, AttributeError, KeyError, WriterError):
            return False
        self.counts[topic] = 0
        self.subscriptions_by_topic[topic] = self.create_subscription(
            message_type, topic, self._recorder(topic, connection), RECORD_QOS, raw=True)
        return True

    def _recorder(self, topic, connection):
        def record(data):
            now = self.get_clock().now().nanoseconds
            self.writer.write(connection, now, data)
            self.counts[topic] += 1
            self.latest[topic] = data
            if topic == '/joint_states' and self.first_joint_state is None:
                self.first_joint_state = now
                stamp = deserialize_message(data, JointState).header.stamp
                self.first_stamp = stamp.sec + 1e-9 * stamp.nanosec
        return record

    def node_publications(self, node_name):
        """Return {topic: type} of what ``node_name`` publishes, as discovered so far."""
        try:
            found = self.get_publisher_names_and_types_by_node(node_name, '/')
        except RuntimeError:   # NodeNameNonExistentError: not discovered yet
            return {}
        return {topic: types[0] for topic, types in found
                if types and topic not in IGNORED_TOPICS}

    def twist(self, topic):
        """Return the latest (v_x, v_y, omega) received on ``topic``, or None."""
        sample = self.sample(topic)
        return None if sample is None else sample[1]

    def sample(self, topic):
        """
        Return the latest sample on ``topic``: (time, (v_x, v_y, omega)), or None.

        The time is the header stamp in seconds after the first joint state's.
        """
        data = self.latest.get(topic)
        if data is None:
            return None
        message = deserialize_message(data, TwistStamped)
        twist, stamp = message.twist, message.header.stamp
        t = stamp.sec + 1e-9 * stamp.nanosec - (self.first_stamp or 0.0)
        return t, (twist.linear.x, twist.linear.y, twist.angular.z)

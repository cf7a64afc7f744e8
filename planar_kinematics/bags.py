"""
rosbag2 input and output for the offline tools, with the rosbags library (no rclpy).

Topic names and frame ids are the node's: ``/link_twists/<frame>`` and
``/body_frame/twist``, geometry_msgs/msg/TwistStamped, frame ids with
``frame_prefix``.  Messages are (de)serialized with the ROS 2 Jazzy typestore.
Every problem with a file or topic raises :class:`BagError` with a one-line
message for the user.
"""

from collections import namedtuple
import contextlib
import functools
import math
from pathlib import Path
import sys
import time

import numpy as np
from planar_kinematics.chain import POINTS
from planar_kinematics.pipeline import frame_ids, Pipeline, PUBLISHED
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer, WriterError
from rosbags.serde import SerdeError
from rosbags.typesys import get_typestore, Stores

JOINT_STATE = 'sensor_msgs/msg/JointState'
TWIST_STAMPED = 'geometry_msgs/msg/TwistStamped'
BETA_TOPIC = '/body_frame/twist'
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}

OutputTopic = namedtuple('OutputTopic', ['topic', 'frame_id', 'point', 'link'])
OutputTopic.__doc__ = ('One published twist: topic, frame id, point index into LinkFrames '
                       '(None for beta) and link index (None for beta).')


class BagError(Exception):
    """A bag, topic or message problem, with a message meant for the user."""


@functools.lru_cache(maxsize=None)
def typestore():
    """Return the ROS 2 Jazzy message types and their CDR (de)serializers, built once."""
    return get_typestore(Stores.ROS2_JAZZY)


def topic_name(name):
    """
    Return a topic name with its leading slash ('joint_states' -> '/joint_states').

    :raises BagError: for an empty name
    """
    stripped = name.strip().lstrip('/')
    if not stripped:
        raise BagError(f'topic name {name!r} is empty')
    return '/' + stripped


def output_topics(config):
    """
    Return the :class:`OutputTopic` of every twist the node publishes for ``config``.

    :param config: :class:`~planar_kinematics.parameters.Config`
    """
    link_ids, beta_id = frame_ids(config)
    topics = [OutputTopic(f'/link_twists/{frame}', link_ids[frame], POINTS.index(point), i)
              for point, i, frame in config.link_topics()]
    topics.append(OutputTopic(BETA_TOPIC, beta_id, None, None))
    return topics


def stamp_seconds(stamp):
    """Return a builtin_interfaces/Time as seconds."""
    return stamp.sec + 1e-9 * stamp.nanosec


def split_ns(ns):
    """Return (sec, nanosec) of an integer time in nanoseconds."""
    return int(ns // 1_000_000_000), int(ns % 1_000_000_000)


def deserialize(connection, timestamp, data):
    """
    Return the rosbags message of one bag record.

    :raises BagError: when the bytes are not a message of the connection's type
    """
    try:
        return typestore().deserialize_cdr(data, connection.msgtype)
    except (SerdeError, KeyError, ValueError, IndexError) as error:
        raise BagError(f'{connection.topic}: the message at bag time {timestamp} ns is not a '
                       f'valid {connection.msgtype} ({error})') from None


def twist_stamped(sec, nanosec, frame_id, xi):
    """
    Return a rosbags geometry_msgs/msg/TwistStamped of a planar twist.

    :param xi: (v_x, v_y, omega)
    """
    types = typestore().types
    vector = types['geometry_msgs/msg/Vector3']
    return types[TWIST_STAMPED](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=frame_id),
        twist=types['geometry_msgs/msg/Twist'](
            linear=vector(x=float(xi[0]), y=float(xi[1]), z=0.0),
            angular=vector(x=0.0, y=0.0, z=float(xi[2]))))


@contextlib.contextmanager
def reading(path):
    """
    Open a rosbag2 (its directory, or a single .mcap / .db3 file) for reading.

    :return: a context manager giving the open :class:`rosbags.rosbag2.Reader`
    :raises BagError: when it is missing or not a readable rosbag2
    """
    path = Path(path)
    if not path.exists():
        raise BagError(f'{path}: no such bag')
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, FileNotFoundError, OSError, ValueError, KeyError) as error:
        raise BagError(f'{path}: not a readable rosbag2 ({error})') from None
    try:
        yield reader
    finally:
        reader.close()


@contextlib.contextmanager
def writing(path, storage='mcap'):
    """
    Create a new rosbag2 (format version 9) and close it, metadata written, at the end.

    :param storage: ``'mcap'`` or ``'sqlite3'``
    :return: a context manager giving the open :class:`rosbags.rosbag2.Writer`
    :raises BagError: when ``path`` exists or cannot be created
    """
    path = Path(path)
    if path.exists():
        raise BagError(f'{path} exists already: choose a new output path (rosbag2 never '
                       'overwrites)')
    try:
        writer = Writer(path, version=9, storage_plugin=STORAGES[storage])
        writer.open()
    except (WriterError, OSError) as error:
        raise BagError(f'{path}: cannot create bag ({error})') from None
    try:
        yield writer
    finally:
        writer.close()


def add_connection(writer, topic, msgtype):
    """Add a connection for ``topic`` of ``msgtype`` (a Jazzy type) and return it."""
    return writer.add_connection(topic, msgtype, typestore=typestore())


def connections_of(reader, topic, msgtype, required=True, why=''):
    """
    Return the reader's connections on ``topic``, checking their message type.

    :raises BagError: when the topic is missing (and required) or of another type
    """
    found = [c for c in reader.connections if c.topic == topic]
    if not found:
        if required:
            listing = ', '.join(sorted({c.topic for c in reader.connections})) or 'none'
            raise BagError(f'{reader.path}: no topic {topic}{why} (topics in the bag: '
                           f'{listing})')
        return []
    wrong = sorted({c.msgtype for c in found if c.msgtype != msgtype})
    if wrong:
        raise BagError(f'{reader.path}: topic {topic} has type {", ".join(wrong)}, expected '
                       f'{msgtype}')
    return found


class Progress:
    """A one-line progress bar on a stream, redrawn at most ten times a second."""

    def __init__(self, total, label, stream=sys.stderr, enabled=True, width=30):
        self.total = max(int(total), 1)
        self.label = label
        self.stream = stream
        self.enabled = enabled
        self.width = width
        self._last = -math.inf
        self._drawn = False

    def update(self, done, force=False):
        """Redraw with ``done`` of ``total`` items (throttled unless ``force``)."""
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.1:
            return
        self._last = now
        fraction = min(done / self.total, 1.0)
        filled = int(round(fraction * self.width))
        self.stream.write(f'\r{self.label} [{"#" * filled}{"." * (self.width - filled)}] '
                          f'{100 * fraction:3.0f}% {done}/{self.total}')
        self.stream.flush()
        self._drawn = True

    def finish(self, done):
        """Draw the final state and end the line."""
        if self.enabled:
            self.update(done, force=True)
            self.stream.write('\n')
            self.stream.flush()


def input_connections(reader, config, joint_topic='/joint_states', twist_topic='/body_twist'):
    """
    Return the (joint state, body twist) connections a replay of ``config`` reads.

    :raises BagError: when joint states are missing, or a mobile chain's body
        twist (unless twist.assume_zero), or either has the wrong type
    """
    joints = connections_of(reader, topic_name(joint_topic), JOINT_STATE,
                            why=' (set --joint-states to the JointState topic)')
    twists = []
    if config.chain.mobile and config.twist_source == 'topic':   # connection: from the shape
        twists = connections_of(
            reader, topic_name(twist_topic), TWIST_STAMPED, required=not config.assume_zero,
            why=(' (a mobile chain needs the body twist: set --body-twist, or '
                 'twist.assume_zero: true in the params file)'))
    return joints, twists


def replay(reader, config, joint_topic='/joint_states', twist_topic='/body_twist',
           progress=None, counts=None):
    """
    Run the node's per-message computation over a bag's joint states and twists.

    Messages are taken in bag (receive) order, as the node would have received
    them; a message's time is its header stamp, or its bag time when the stamp
    is zero (the node uses its clock then).

    :param reader: an open :class:`rosbags.rosbag2.Reader`
    :param config: :class:`~planar_kinematics.parameters.Config`
    :param progress: a :class:`Progress` over the bag's messages, or None
    :param counts: a dict to fill with ``joint_states``, ``body_twists`` and
        ``outcomes`` / ``reasons`` (outcome -> count / first reason), or None
    :return: iterator of (bag time ns, (sec, nanosec) stamp, LinkFrames of (N, 3), xi_beta)
    :raises BagError: for a missing or mistyped topic
    """
    joints, twists = input_connections(reader, config, joint_topic, twist_topic)
    twist_ids = {c.id for c in twists}
    pipeline = Pipeline(config)
    counts = {} if counts is None else counts
    counts.update(joint_states=0, body_twists=0, outcomes={}, reasons={})
    done = 0
    for connection, timestamp, data in reader.messages(connections=joints + twists):
        done += 1
        if progress is not None:
            progress.update(done)
        msg = deserialize(connection, timestamp, data)
        stamp = msg.header.stamp
        t = stamp_seconds(stamp) if (stamp.sec or stamp.nanosec) else timestamp * 1e-9
        if connection.id in twist_ids:
            counts['body_twists'] += 1
            pipeline.body_twist(t, (msg.twist.linear.x, msg.twist.linear.y,
                                    msg.twist.angular.z))
            continue
        counts['joint_states'] += 1
        update = pipeline.joint_state(t, list(msg.name), msg.position, msg.velocity)
        counts['outcomes'][update.outcome] = counts['outcomes'].get(update.outcome, 0) + 1
        if update.outcome != PUBLISHED:
            counts['reasons'].setdefault(update.outcome, update.reason)
            continue
        sec_nanosec = (stamp.sec, stamp.nanosec) if (stamp.sec or stamp.nanosec) else split_ns(
            timestamp)
        yield timestamp, sec_nanosec, update.links, update.beta
    if progress is not None:
        progress.finish(done)


Series = namedtuple('Series', ['t', 'values'])
Series.__doc__ = 'Samples over time: ``t`` (M,) seconds and ``values`` (M, k).'

Run = namedtuple('Run', ['joints', 'twists', 'source'])
Run.__doc__ = ('What a plot needs: ``joints`` a Series of r (or None), ``twists`` topic -> '
               'Series of (v_x, v_y, omega), ``source`` how the twists were obtained.')


def _series(times, values, width):
    if not times:
        return Series(np.zeros(0), np.zeros((0, width)))
    order = np.argsort(times, kind='stable')
    return Series(np.asarray(times)[order], np.asarray(values, dtype=float)[order])


def read_run(path, config, joint_topic='/joint_states', twist_topic='/body_twist'):
    """
    Read what a plot of ``path`` needs: the joint values and the node's twists.

    Twists come from the bag's ``/link_twists/*`` and ``/body_frame/twist``
    topics when it has them (a bag of node outputs, or the demo's bag), else
    they are computed from its joint states exactly as :func:`replay` does.

    :raises BagError: when the bag has neither joint states nor twists for ``config``
    """
    joint_topic, twist_topic = topic_name(joint_topic), topic_name(twist_topic)
    wanted = {topic.topic for topic in output_topics(config)}
    with reading(path) as reader:
        present = {c.topic for c in reader.connections}
        joints = connections_of(reader, joint_topic, JOINT_STATE, required=False)
        recorded = [c for c in reader.connections if c.topic in wanted]
        for c in recorded:
            connections_of(reader, c.topic, TWIST_STAMPED)
        if not joints and not recorded:
            listing = ', '.join(sorted(present)) or 'none'
            raise BagError(f'{reader.path}: neither {joint_topic} nor any twist topic of this '
                           f'params file (e.g. {BETA_TOPIC}); topics in the bag: {listing}')
        index = {name: j for j, name in enumerate(config.chain.joint_names)}
        joint_t, joint_r = [], []
        # No connections would mean all of them to rosbags: read joints only if present.
        for connection, timestamp, data in (reader.messages(connections=joints) if joints
                                            else ()):
            msg = deserialize(connection, timestamp, data)
            position = dict(zip(msg.name, msg.position))
            if all(name in position for name in index):
                stamp = msg.header.stamp
                joint_t.append(stamp_seconds(stamp) if (stamp.sec or stamp.nanosec)
                               else timestamp * 1e-9)
                joint_r.append([position[name] for name in config.chain.joint_names])
        samples = {topic: ([], []) for topic in wanted}
        if recorded:
            source = 'recorded'
            for connection, timestamp, data in reader.messages(connections=recorded):
                msg = deserialize(connection, timestamp, data)
                stamp = msg.header.stamp
                t, xi = samples[connection.topic]
                t.append(stamp_seconds(stamp) if (stamp.sec or stamp.nanosec)
                         else timestamp * 1e-9)
                xi.append((msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z))
        else:
            source = 'computed'
            topics = output_topics(config)
            for _, (sec, nanosec), links, beta in replay(reader, config, joint_topic,
                                                         twist_topic):
                for topic in topics:
                    t, xi = samples[topic.topic]
                    t.append(sec + 1e-9 * nanosec)
                    xi.append(beta if topic.point is None else links[topic.point][topic.link])
    n = config.chain.n
    return Run(_series(joint_t, joint_r, n) if joint_t else None,
               {topic: _series(t, xi, 3) for topic, (t, xi) in samples.items() if t},
               source)

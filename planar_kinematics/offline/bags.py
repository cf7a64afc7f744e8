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
from pathlib import Path

import numpy as np
from planar_kinematics.core.bounds import in_bounds
from planar_kinematics.core.chain import LinkFrames, POINTS
from planar_kinematics.offline.errors import OfflineError
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.runtime.update import frame_ids, Pipeline, PUBLISHED
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer, WriterError
from rosbags.serde import SerdeError
from rosbags.typesys import get_typestore, Stores

JOINT_STATE = 'sensor_msgs/msg/JointState'
TWIST_STAMPED = 'geometry_msgs/msg/TwistStamped'
BETA_TOPIC = '/body_frame/twist'
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
# Published updates written at once by the bag tool (its messages from CDR templates).
CHUNK = 1024

OutputTopic = namedtuple('OutputTopic', ['topic', 'frame_id', 'point', 'link'])
OutputTopic.__doc__ = ('One published twist: topic, frame id, point index into LinkFrames '
                       '(None for beta) and link index (None for beta).')


class BagError(OfflineError):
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

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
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


class TwistTemplate:
    """
    The CDR bytes of the TwistStamped messages of one output topic, built a chunk at a time.

    A message of one frame id has a constant length (its layout:
    :func:`~planar_kinematics.pipeline.wire.twist_stamped_layout`, as the node
    writes it).  Only the stamp, v_x, v_y and omega change, so the bytes are a
    template with those fields filled in for all updates at once (the same
    bytes as ``serialize_cdr`` of :func:`twist_stamped`, checked by the tests).
    """

    def __init__(self, topic):
        """Lay out the bytes of ``topic`` (an :class:`OutputTopic`)."""
        self.point, self.link = topic.point, topic.link
        middle, offset = wire.twist_stamped_layout(topic.frame_id)
        self.size = offset + 48
        head = wire.ENCAPSULATION + bytes(8) + middle
        self.template = np.frombuffer(head.ljust(self.size, b'\0'), dtype=np.uint8)
        self.dtype = np.dtype({'names': ['sec', 'nanosec', 'twist'],
                               'formats': ['<i4', '<u4', ('<f8', (6,))],
                               'offsets': [4, 8, offset], 'itemsize': self.size})

    def messages(self, sec, nanosec, xi):
        """
        Return the serialized messages of M updates.

        :param sec: M header stamp seconds
        :param nanosec: M header stamp nanoseconds
        :param xi: (M, 3) twists (v_x, v_y, omega)
        :return: list of M bytes
        """
        M, size = len(sec), self.size
        raw = np.empty((M, size), dtype=np.uint8)
        raw[:] = self.template
        fields = raw.reshape(-1).view(self.dtype)
        fields['sec'], fields['nanosec'] = sec, nanosec
        twist = fields['twist']
        twist[:, 0], twist[:, 1], twist[:, 5] = xi[:, 0], xi[:, 1], xi[:, 2]
        data = raw.tobytes()
        return [data[k:k + size] for k in range(0, M * size, size)]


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


def input_connections(reader, config, joint_topic='/joint_states', twist_topic='/body_twist'):
    """
    Return the (joint state, body twist) connections a replay of ``config`` reads.

    The joints are checked first: a params file whose chain joints are in no
    joint state of the bag is refused for that (:func:`check_joint_names`, the
    plot tool's verdict), before any optional input such as the body twist.

    :raises BagError: when joint states are missing, name no joint of the
        chain, lack a mobile chain's body twist (unless twist.assume_zero), or
        either topic has the wrong type
    """
    joints = connections_of(reader, topic_name(joint_topic), JOINT_STATE,
                            why=' (set --joint-states to the JointState topic)')
    names_seen, joint_states = joint_names_in(reader, joints, config.chain.joint_names)
    check_joint_names(reader, config, names_seen, joint_states)
    twists = []
    if config.chain.mobile and config.twist.source == 'topic':   # connection: from the shape
        twists = connections_of(
            reader, topic_name(twist_topic), TWIST_STAMPED, required=not config.twist.assume_zero,
            why=(' (a mobile chain needs the body twist: set --body-twist, or '
                 'twist.assume_zero: true in the params file)'))
    return joints, twists


def joint_names_in(reader, joints, wanted):
    """
    Return (the names the joint states carry, how many were read) until all ``wanted`` show.

    Reads the joint states from the start and stops at the first point where
    every wanted name has been seen (the first message, for a bag that
    matches), so a mismatch costs one pass and a match almost nothing.
    """
    names_seen, count, missing = set(), 0, set(wanted)
    # No connections would mean all of them to rosbags.
    for connection, timestamp, data in (reader.messages(connections=joints) if joints else ()):
        names = deserialize(connection, timestamp, data).name
        count += 1
        names_seen.update(names)
        missing.difference_update(names)
        if not missing:
            break
    return names_seen, count


def _time_of(stamp, timestamp):
    """Return a message's time in seconds: its header stamp, or its bag time when zero."""
    return stamp_seconds(stamp) if (stamp.sec or stamp.nanosec) else timestamp * 1e-9


def replay_chunks(reader, config, joint_topic='/joint_states', twist_topic='/body_twist',
                  progress=None, counts=None, chunk=CHUNK, observe=None):
    """
    Run the node's per-message update over a bag, giving the published updates in chunks.

    Messages are taken in bag (receive) order, as the node would have received
    them; a message's time is its header stamp, or its bag time when the stamp
    is zero (the node uses its clock then).  Every message goes through the
    node's own :class:`~planar_kinematics.pipeline.runtime.update.Pipeline`, one by
    one, so the tool answers a stream as the node does (input tracking,
    timeouts, drops, the kinematics); the chunks only group the results for
    writing.

    :param reader: an open :class:`rosbags.rosbag2.Reader`
    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
    :param progress: a callable taking the number of messages read since its
        last call, or None
    :param counts: a dict to fill with ``joint_states``, ``body_twists`` and
        ``outcomes`` / ``reasons`` (outcome -> count / first reason), or None
    :param chunk: the most updates in one :class:`Chunk`
    :param observe: a callable taking (bag time ns, time s, the Pipeline, its
        Update) of every joint state, published or not (the tables), or None
    :return: iterator of :class:`Chunk`
    :raises BagError: for a missing or mistyped topic, or a bag whose joint
        states never name some chain joint (the params file does not match it)
    """
    joints, twists = input_connections(reader, config, joint_topic, twist_topic)
    twist_ids = {c.id for c in twists}
    counts = {} if counts is None else counts
    counts.update(joint_states=0, body_twists=0, outcomes={}, reasons={})
    pipeline = Pipeline(config)
    rows = []   # (bag time, (sec, nanosec), Update) of published updates not yet given
    done = 0
    for connection, timestamp, data in reader.messages(connections=joints + twists):
        done += 1
        if progress is not None and done % 256 == 0:
            progress(256)
        msg = deserialize(connection, timestamp, data)
        row = _replay_message(pipeline, msg, timestamp, connection.id in twist_ids, counts,
                              observe)
        if row is None:
            continue
        rows.append(row)
        if len(rows) == chunk:
            yield _chunk_of(rows)
            rows = []
    if rows:
        yield _chunk_of(rows)
    if progress is not None:
        progress(done % 256)


def _replay_message(pipeline, msg, timestamp, is_twist, counts, observe):
    """
    Give one bag message to ``pipeline``, counting it in ``counts``.

    :param is_twist: whether ``msg`` is a body twist (else a joint state)
    :return: the row (bag time, (sec, nanosec), Update) of a published update,
        or None
    """
    stamp = msg.header.stamp
    t = _time_of(stamp, timestamp)
    if is_twist:
        counts['body_twists'] += 1
        pipeline.body_twist(t, (msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z))
        return None
    counts['joint_states'] += 1
    update = pipeline.joint_state(t, list(msg.name), msg.position, msg.velocity)
    outcomes = counts['outcomes']
    outcomes[update.outcome] = outcomes.get(update.outcome, 0) + 1
    if observe is not None:
        observe(timestamp, t, pipeline, update)
    if update.outcome != PUBLISHED:
        counts['reasons'].setdefault(update.outcome, update.reason)
        return None
    return (timestamp, (stamp.sec, stamp.nanosec) if (stamp.sec or stamp.nanosec)
            else split_ns(timestamp), update)


def check_joint_names(reader, config, names_seen, joint_states):
    """
    Raise when a bag's joint states never name some chain joint: the wrong params file.

    :raises BagError: naming the chain's joints and the bag's
    """
    absent = [name for name in config.chain.joint_names if name not in names_seen]
    if joint_states and absent:
        raise BagError(
            f'{reader.path}: the params file does not match the bag: chain joints {absent} '
            f"are in no joint state (the chain's joints: {list(config.chain.joint_names)}; "
            f"the bag's: {sorted(names_seen)})")


def replay(reader, config, joint_topic='/joint_states', twist_topic='/body_twist',
           progress=None, counts=None):
    """
    Run :func:`replay_chunks` and give its updates one by one.

    :return: iterator of (bag time ns, (sec, nanosec) stamp, LinkFrames of (N, 3), xi_beta)
    """
    for part in replay_chunks(reader, config, joint_topic, twist_topic, progress, counts):
        for m, timestamp in enumerate(part.timestamps):
            yield (timestamp, (part.sec[m], part.nanosec[m]),
                   LinkFrames(*(None if x is None else x[m] for x in part.links)), part.beta[m])


Chunk = namedtuple('Chunk', ['timestamps', 'sec', 'nanosec', 'links', 'beta'])
Chunk.__doc__ = ('Consecutive published updates: bag times (ns), header stamps (sec, nanosec '
                 'lists), a LinkFrames of (M, N, 3) twists (None for a point not published) '
                 'and (M, 3) xi_beta.')


def _chunk_of(rows):
    """Return the :class:`Chunk` of published pipeline Updates [(bag time, stamp, Update)]."""
    first = rows[0][2]
    return Chunk([row[0] for row in rows], [row[1][0] for row in rows],
                 [row[1][1] for row in rows],
                 LinkFrames(*(None if x is None else np.array(
                     [row[2].links[k] for row in rows], dtype=float)
                     for k, x in enumerate(first.links))),
                 np.array([row[2].beta for row in rows], dtype=float))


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


def _joint_positions(reader, config, joints):
    """
    Return (stamps, chain positions) of the joint states on ``joints`` that name every joint.

    Only those the node takes: no NaN or huge position (a snapshot of one cannot be drawn).
    """
    joint_t, joint_r = [], []
    # No connections would mean all of them to rosbags: read joints only if present.
    names_seen, joint_states = set(), 0
    for connection, timestamp, data in (reader.messages(connections=joints) if joints
                                        else ()):
        msg = deserialize(connection, timestamp, data)
        joint_states += 1
        names_seen.update(msg.name)
        position = dict(zip(msg.name, msg.position))
        if all(name in position for name in config.chain.joint_names):
            r = [position[name] for name in config.chain.joint_names]
            if in_bounds(r):
                joint_t.append(_time_of(msg.header.stamp, timestamp))
                joint_r.append(r)
    check_joint_names(reader, config, names_seen, joint_states)
    return joint_t, joint_r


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
        joint_t, joint_r = _joint_positions(reader, config, joints)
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

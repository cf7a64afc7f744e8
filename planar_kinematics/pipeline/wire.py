"""
The CDR wire form of the messages of every update: JointState and twists in, TwistStamped out.

ROS 2 sends a message as a 4-byte encapsulation header (``00 01``: CDR, little
endian; ``00 00``: big endian) and then its fields in order, each aligned to its
own size counted from the end of that header (XCDR1, what rmw_fastrtps and
rosbag2 write).  A string is a uint32 length (with its NUL) and the bytes; a
sequence is a uint32 count and the elements.

Reading a JointState or a body twist (TwistStamped, TwistWithCovarianceStamped)
and writing a TwistStamped here, with :mod:`struct`, costs a fraction of building
message objects and converting them: the node does it for every message, and
the bag tool lays out its TwistStamped the same way.  What the reader does not expect (another
encapsulation, lengths that run past the end) it hands back as None, for the
caller's full deserializer.  The tests hold both to rclpy's and rosbags'
serializers.  No rclpy here.
"""

from collections import namedtuple
import struct

ENCAPSULATION = b'\x00\x01\x00\x00'   # CDR, little endian, no options
_HEADER = 4                           # alignment counts from the end of the encapsulation
_TWIST = struct.Struct('<6d')
_STAMP = struct.Struct('<iI')
# The second encapsulation byte -> (byte order, uint32, header stamp and frame id length).
_ORDERS = {order: (char, struct.Struct(char + 'I'), struct.Struct(char + 'iII'))
           for order, char in ((1, '<'), (0, '>'))}
_DOUBLES = {}   # (byte order, count) -> the Struct of count float64

JointStateFields = namedtuple('JointStateFields', ['sec', 'nanosec', 'name', 'position',
                                                   'velocity'])
TwistFields = namedtuple('TwistFields', ['sec', 'nanosec', 'twist', 'covariance'])
TwistFields.__doc__ = (
    'What the node uses of a geometry_msgs/TwistStamped or TwistWithCovarianceStamped: the '
    'header stamp, the twist (linear x, y, z, angular x, y, z) and, of the latter, the '
    'row-major 6 x 6 covariance (36 floats), else None.')
JointStateFields.__doc__ = (
    'What the node uses of a sensor_msgs/JointState: the header stamp, the joint names (a '
    'tuple) and the position and velocity (tuples of floats, velocity possibly empty).')


def _padding(offset, size):
    """Return the bytes of padding before a field of ``size`` bytes at ``offset``."""
    return -(offset - _HEADER) % size


def stamp(sec, nanosec):
    """Return the first 12 bytes of a message with this header stamp: encapsulation, stamp."""
    return ENCAPSULATION + _STAMP.pack(sec, nanosec)


def twist_stamped_layout(frame_id):
    """
    Return how a geometry_msgs/TwistStamped of ``frame_id`` is laid out.

    :return: (the bytes between the stamp and the twist: the frame id string and
        its padding; the offset of the six doubles from the start of the message)
    """
    frame = frame_id.encode('utf-8') + b'\0'
    middle = struct.pack('<I', len(frame)) + frame
    end = len(ENCAPSULATION) + _STAMP.size + len(middle)
    middle += bytes(_padding(end, 8))
    return middle, end + _padding(end, 8)


class TwistStamped:
    """The serialized geometry_msgs/TwistStamped of one frame id."""

    def __init__(self, frame_id):
        """Lay out the constant part: the frame id and its padding."""
        self.frame_id = frame_id
        self._middle = twist_stamped_layout(frame_id)[0]

    def serialize(self, start, xi):
        """
        Return the message of one update.

        :param start: :func:`stamp` of the header stamp
        :param xi: (v_x, v_y, omega): linear.x, linear.y, angular.z, the others zero;
            or all six (a URDF frame's twist,
            :mod:`~planar_kinematics.pipeline.description.urdf_frames`)
        """
        if len(xi) == 6:
            return start + self._middle + _TWIST.pack(*xi)
        return start + self._middle + _TWIST.pack(xi[0], xi[1], 0.0, 0.0, 0.0, xi[2])


def read_twist(data, covariance=False):
    """
    Return the :data:`TwistFields` of a serialized twist, or None when not laid out as expected.

    :param data: a TwistStamped, or with ``covariance`` a TwistWithCovarianceStamped
    """
    try:
        header = _header(data)
        if header is None:
            return None
        order, _, sec, nanosec, offset = header
        offset += _padding(offset, 8)
        count = 42 if covariance else 6            # the twist, then the covariance
        if offset + 8 * count > len(data):
            return None
        values = _float64s(order, count).unpack_from(data, offset)
    except struct.error:
        return None
    return TwistFields(sec, nanosec, values[:6], values[6:] if covariance else None)


def _header(data):
    """
    Return (byte order, its uint32, sec, nanosec, the offset past header.frame_id), or None.

    :raises struct.error: when the bytes end inside the header
    """
    if len(data) < 16 or data[0] != 0 or data[1] not in _ORDERS:
        return None
    order, uint32, head = _ORDERS[data[1]]
    sec, nanosec, length = head.unpack_from(data, 4)
    return order, uint32, sec, nanosec, 16 + length


def _float64s(order, count):
    """Return the Struct of ``count`` float64 in a byte order, made once per length."""
    doubles = _DOUBLES.get((order, count))
    if doubles is None:
        if len(_DOUBLES) >= 64:   # a stream whose lengths keep changing: no unbounded cache
            _DOUBLES.clear()
        doubles = _DOUBLES[order, count] = struct.Struct(f'{order}{count}d')
    return doubles


class JointStateReader:
    """
    Read serialized sensor_msgs/JointState messages into :data:`JointStateFields`.

    The names of a stream rarely change: the bytes of the last names are kept,
    and a message that starts its names with the same bytes gets the same
    tuple without decoding them again.
    """

    def __init__(self):
        """Start with no names known."""
        self._names_bytes = None
        self._names = ()

    def read(self, data):
        """
        Return the fields of one message, or None when it is not laid out as expected.

        :param data: the serialized message (bytes)
        """
        try:
            return self._read(data)
        except (struct.error, UnicodeDecodeError, IndexError):
            return None

    def _read(self, data):
        header = _header(data)
        if header is None:
            return None
        order, uint32, sec, nanosec, offset = header
        offset += _padding(offset, 4)
        start = offset
        known = self._names_bytes
        if known is not None and data.startswith(known, start):
            names, offset = self._names, start + len(known)
        else:
            (count,) = uint32.unpack_from(data, offset)
            offset += 4
            names = []
            for _ in range(count):
                offset += _padding(offset, 4)
                (length,) = uint32.unpack_from(data, offset)
                end = offset + 4 + length
                if length == 0 or end > len(data):
                    return None
                names.append(data[offset + 4:end - 1].decode('utf-8'))
                offset = end
            names = tuple(names)
            self._names_bytes, self._names = bytes(data[start:offset]), names
        position, offset = _doubles(data, offset, order, uint32)
        if position is None:
            return None
        velocity, offset = _doubles(data, offset, order, uint32)
        if velocity is None:
            return None
        return JointStateFields(sec, nanosec, names, position, velocity)


def _doubles(data, offset, order, uint32):
    """Return (the float64 sequence at offset, the offset after it), or (None, offset)."""
    offset += _padding(offset, 4)
    (count,) = uint32.unpack_from(data, offset)
    offset += 4
    if count:
        offset += _padding(offset, 8)
    end = offset + 8 * count
    if end > len(data):
        return None, offset
    return _float64s(order, count).unpack_from(data, offset), end

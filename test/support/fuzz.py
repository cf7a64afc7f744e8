"""
Hostile input streams for the pipeline's property tests, and the checks they share.

:func:`stream` draws random JointState and TwistStamped messages (random
subsets of the joints, unknown and duplicate names, wrong lengths, NaN, +-inf,
1e308, denormals; zero, negative, repeated, decreasing and huge stamps)
interleaved with good messages; :func:`assert_finite` and
:func:`assert_equal_history_free` check what the pipeline published.
:func:`raw_payloads` makes the bytes a publisher can send instead of a message
(empty, truncated, bit-flipped, random, huge lengths, foreign encapsulations).
"""

import math
import struct

from hypothesis import strategies as st
import numpy as np

GOOD_COVARIANCE = [0.0] * 36
for _k in (0, 7, 35):
    GOOD_COVARIANCE[_k] = 0.04
# The joints of test_fuzz's chain; test_fuzz_swimmer's q1, q2 are among them.
JOINTS = ['q1', 'q2', 'q3', 'q4']
NAMES = JOINTS + ['unknown', 'gripper']
# Fields of a published update that do not depend on the history (odometry pose).
HISTORY_FREE = ('xi_beta', 'links_beta', 'jacobians')

NASTY = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1.5e308, 1e306, 5e-324,
                         -5e-324, 1e100, 1e101, 0.0, -0.0, 2.2250738585072014e-308])
VALUE = st.one_of(NASTY, st.floats(-4.0, 4.0),
                  st.floats(allow_nan=True, allow_infinity=True))
MODERATE = st.floats(-1.5, 1.5)


@st.composite
def bad_message(draw, last, next_good):
    """Return ('joints', t, names, positions, velocities) or ('twist', t, xi), mostly bad."""
    t = draw(st.one_of(
        st.just(last),                                   # repeated
        st.floats(last - 0.9, last),                     # slightly out of order
        st.floats(last, next_good, exclude_max=True),    # in between
        st.sampled_from([0.0, -5.0, -1e-9, 1e9, 2.0 ** 31, 1e300, math.nan, math.inf,
                         -math.inf, 5e-324]),
        st.floats(0.0, last)))                           # decreasing, far back
    if draw(st.booleans()):
        covariance = draw(st.one_of(st.none(), st.just(GOOD_COVARIANCE),
                                    st.lists(VALUE, min_size=36, max_size=36),
                                    st.lists(VALUE, max_size=40)))
        return ('twist', t, (draw(VALUE), draw(VALUE), draw(VALUE)), covariance)
    names = draw(st.lists(st.sampled_from(NAMES), max_size=7))
    n = len(names)
    positions = draw(st.one_of(st.lists(VALUE, min_size=n, max_size=n),
                               st.lists(VALUE, max_size=7)))
    velocities = draw(st.one_of(st.just([]), st.lists(VALUE, min_size=n, max_size=n),
                                st.lists(VALUE, max_size=7)))
    return ('joints', t, names, positions, velocities)


@st.composite
def stream(draw, joints=4, events_between=(40, 80)):
    """Return a list of events: bad messages and ('good', t, r, r_dot, xi) of ``joints``."""
    events, last = [], 100.0
    next_good = last + draw(st.floats(0.01, 0.4))
    for _ in range(draw(st.integers(*events_between))):
        if draw(st.integers(0, 2)) == 0:
            r = draw(st.lists(MODERATE, min_size=joints, max_size=joints))
            r_dot = draw(st.lists(MODERATE, min_size=joints, max_size=joints))
            xi = (draw(MODERATE), draw(MODERATE), draw(MODERATE))
            events.append(('good', next_good, r, r_dot, xi))
            last, next_good = next_good, next_good + draw(st.floats(0.01, 0.4))
        else:
            events.append(draw(bad_message(last, next_good)))
    return events


def assert_finite(value, where='update'):
    """Assert every number in nested tuples, lists and arrays is finite (not non_finite)."""
    if value is None or isinstance(value, str):
        return
    if isinstance(value, (bool, int, float, np.floating)):
        assert math.isfinite(value), where
    elif isinstance(value, np.ndarray):
        assert np.all(np.isfinite(value)), where
    else:
        for k, v in enumerate(value):
            assert_finite(v, f'{where}[{k}]')


def _assert_same(a, b):
    """Assert two nested outputs equal: tuples (LinkFrames) element by element, arrays exactly."""
    if isinstance(a, tuple) and not hasattr(a, 'shape'):
        assert isinstance(b, tuple) and len(a) == len(b)
        for x, y in zip(a, b):
            _assert_same(x, y)
    elif a is None or b is None:
        assert a is None and b is None
    else:
        np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def assert_equal_history_free(update, expected, representation):
    """Assert the fields of two published updates that do not depend on the history."""
    if representation == 'body' or expected.world is None or (
            expected.world.pose is None and representation != 'body'):
        assert update.links == expected.links
        assert update.beta == expected.beta
    if expected.world is not None:
        for field in HISTORY_FREE:
            _assert_same(getattr(update.world, field), getattr(expected.world, field))
    for a, b in zip(update.poses, expected.poses):
        np.testing.assert_array_equal(a, b)
    if expected.covariances is not None:
        _assert_same(tuple(update.covariances), tuple(expected.covariances))


# -- raw payloads: bytes as any publisher can send them (rclpy publishes bytes as they are) --

MAX_UINT32 = 2 ** 32 - 1
# The encapsulation ids ROS 2 does not write for these types: CDR big endian (claimed by
# little-endian bytes), PL_CDR, XCDR2 plain, delimited and parameter-list, and nonsense.
FOREIGN_ENCAPSULATIONS = [b'\x00\x00', b'\x00\x02', b'\x00\x03', b'\x00\x06', b'\x00\x07',
                          b'\x00\x08', b'\x00\x0a', b'\x00\x0b', b'\x01\x01', b'\xff\xff']


def length_offsets(data, fields, stamp=True):
    """
    Return the offsets of every uint32 length or count of a little-endian CDR message.

    :param fields: the message's variable fields in order, after the header stamp
        (with ``stamp``): ``string``, ``strings`` (a sequence of strings) or
        ``doubles`` (a sequence of float64); fixed fields after the last are not
        needed
    """
    def aligned(offset, size):
        return offset + (-(offset - 4) % size)   # alignment counts from the header's end

    offsets, offset = [], 12 if stamp else 4
    for kind in fields:
        offset = aligned(offset, 4)
        offsets.append(offset)
        (count,) = struct.unpack_from('<I', data, offset)
        offset += 4
        if kind == 'string':
            offset += count
        elif kind == 'strings':
            for _ in range(count):
                offset = aligned(offset, 4)
                offsets.append(offset)
                (length,) = struct.unpack_from('<I', data, offset)
                offset += 4 + length
        else:
            offset = aligned(offset, 8) if count else offset
            offset += 8 * count
    return offsets


def raw_payloads(rng, valid, fields, stamp=True, truncated=20, flipped=30, random=15,
                 flip_within=None):
    """
    Return [(kind, bytes)]: hostile forms of one valid serialized message, seeded by ``rng``.

    Empty; truncated at ``truncated`` lengths; 1 to 3 bits flipped (within the first
    ``flip_within`` bytes, all by default) ``flipped`` times; ``random`` random
    buffers (half of them behind a valid encapsulation); every length or count
    set to 2^32 - 1, 2^31, a million, and one less and one more than it is (a
    string without its NUL); every foreign encapsulation in front of the rest.

    :param fields: the layout, as :func:`length_offsets` takes it
    """
    payloads = [('empty', b'')]
    for k in sorted(rng.choice(np.arange(1, len(valid)), size=min(truncated, len(valid) - 1),
                               replace=False)):
        payloads.append((f'truncated to {k} of {len(valid)} bytes', valid[:k]))
    bits = 8 * (flip_within or len(valid))
    for _ in range(flipped):
        data = bytearray(valid)
        for bit in rng.choice(bits, size=int(rng.integers(1, 4)), replace=False):
            data[bit // 8] ^= 1 << (bit % 8)
        payloads.append(('bit flips', bytes(data)))
    for k in range(random):
        data = rng.bytes(int(rng.integers(1, 2 * len(valid))))
        payloads.append(('random', (valid[:4] + data) if k % 2 else data))
    for offset in length_offsets(valid, fields, stamp):
        (actual,) = struct.unpack_from('<I', valid, offset)
        for value in (MAX_UINT32, 2 ** 31, 1_000_000, actual - 1, actual + 1):
            if 0 <= value <= MAX_UINT32 and value != actual:
                data = bytearray(valid)
                struct.pack_into('<I', data, offset, value)
                payloads.append((f'length {value} at byte {offset}', bytes(data)))
    for encapsulation in FOREIGN_ENCAPSULATIONS:
        payloads.append((f'encapsulation {encapsulation.hex()}', encapsulation + valid[2:]))
    return payloads

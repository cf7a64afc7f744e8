"""
The latest joint values and body twist, checked message by message.

Pure Python/numpy, shared by the node and the bag tool so that both answer the
same input stream the same way.  A message that is bad in any way is dropped
whole and the reason returned; the state is then as if it never arrived.
Times are seconds (a message's stamp, or the receiver's clock where the stamp
is zero).

Bad input: a value that is not finite or beyond +-:data:`MAX_MAGNITUDE` (no
joint, rate or velocity is that large, and products of such values overflow), or
a stamp that is not finite or beyond +-:data:`MAX_STAMP`, drops the message.
Time jumps: a JointState stamped more than :data:`TIME_JUMP_TOLERANCE` before
the newest one accepted means that time went back (a looped bag, a simulator
reset, a restarted driver): every input stamped after the new time (plus the
tolerance) is forgotten and the message is taken as a fresh start.  Smaller
steps back are taken per message (used with velocities; dropped where a rate
must be estimated from them).

Gaps: :class:`GapDetector` finds missed JointStates from the stamps alone.  An
interval between two accepted JointStates of one publisher (one set of names)
longer than :data:`GAP_FACTOR` times the stream's own median period (of its
last :data:`PERIOD_WINDOW` intervals, judged once :data:`MIN_INTERVALS` are
known) is a gap of round(interval / period) - 1 missed messages.  Whether they
were lost on the way or never sent, the shape between the two sides is unknown.
"""

from collections import deque, namedtuple
import math
import statistics

import numpy as np
from planar_kinematics.core.bounds import MAX_MAGNITUDE, MAX_STAMP
from planar_kinematics.pipeline.parameters import CONNECTION, TOPIC

TIME_JUMP_TOLERANCE = 1.0   # seconds a JointState may be stamped before the newest one
GAP_FACTOR = 1.5     # an interval longer than this many median periods is a gap
PERIOD_WINDOW = 64   # intervals of the running median period
MIN_INTERVALS = 8    # intervals known before a gap is judged
MEDIAN_EVERY = 8     # intervals between two recomputations of the median
PUBLISHERS = 8       # name sets followed at once (more: the oldest is forgotten)

Gap = namedtuple('Gap', ['start', 'end', 'missed', 'period'])
Gap.__doc__ = """A gap in the joint_states stream: the stamps ``start`` and ``end`` (s) of the
accepted JointStates on both sides, about ``missed`` messages missed between them
at the stream's median ``period`` (s).
"""


def subscribed_inputs(config):
    """
    Return the input topics a config subscribes to, in a fixed order.

    joint_states always; body_twist for a mobile chain whose twist comes from the
    topic (``twist.source: connection`` computes it from the shape instead).
    """
    if config.chain.mobile and config.twist_source == TOPIC:
        return ('joint_states', 'body_twist')
    return ('joint_states',)


def lossless_inputs(odometry_enabled, twist_source):
    """
    Return the inputs whose every message counts: a lost one corrupts the state.

    The odometry integrates every update, so with it on neither a JointState nor
    a body twist may be lost; with ``twist.source: connection`` the body velocity
    comes from the joint rates, so JointStates may not be lost either.  Other
    inputs only need the latest message.

    :param odometry_enabled: the ``odometry.enabled`` parameter
    :param twist_source: the ``twist.source`` parameter
    :return: a frozenset of topic names
    """
    if odometry_enabled:
        return frozenset(('joint_states', 'body_twist'))
    if twist_source == CONNECTION:
        return frozenset(('joint_states',))
    return frozenset()


def foreign_names_text(names, expected, shown=8):
    """Return the warning for a JointState that names no chain joint: what came, what is wanted."""
    def listed(values):
        values = list(values)
        more = f' and {len(values) - shown} more' if len(values) > shown else ''
        return '[' + ', '.join(values[:shown]) + ']' + more
    return (f'joint_states name no chain joint: received {listed(names)}, the chain expects '
            f'{listed(expected)} (chain.joint_names); ignored')


class GapDetector:
    """
    Gaps in the joint_states stream, judged against each publisher's own median period.

    ``gaps``, ``missed`` and ``longest`` (s) count since the start; a publisher
    is told apart by the names it sends, so that two drivers of parts of one
    chain do not make each other's intervals look like gaps.
    """

    def __init__(self):
        """Start with no stream known."""
        self._streams = {}
        self.gaps = 0
        self.missed = 0
        self.longest = 0.0

    def take(self, t, names=()):
        """
        Take the stamp of an accepted JointState; return the :class:`Gap` it ends, or None.

        :param t: its time in seconds
        :param names: its joint names (which publisher)
        """
        key = tuple(names)
        stream = self._streams.get(key)
        if stream is None:
            if len(self._streams) >= PUBLISHERS:
                del self._streams[next(iter(self._streams))]
            stream = self._streams[key] = [None, deque(maxlen=PERIOD_WINDOW), None, 0]
        last, intervals, period, since = stream
        stream[0] = t
        if last is None or t <= last:
            return None   # the first, or not later (the tracker decided what to do)
        dt = t - last
        gap = None
        if period is not None and dt > GAP_FACTOR * period:
            gap = Gap(last, t, max(1, round(dt / period) - 1), period)
            self.gaps += 1
            self.missed += gap.missed
            self.longest = max(self.longest, dt)
        intervals.append(dt)
        since += 1
        if len(intervals) >= MIN_INTERVALS and (period is None or since >= MEDIAN_EVERY):
            stream[2] = statistics.median(intervals)
            since = 0
        stream[3] = since
        return gap

    def restart(self):
        """Forget the last stamps (time went back): the next interval starts afresh."""
        for stream in self._streams.values():
            stream[0] = None


class Dropped(str):
    """Why a message was dropped: the text, with a ``kind`` for throttling warnings."""

    def __new__(cls, kind, text):
        reason = super().__new__(cls, text)
        reason.kind = kind
        return reason


def _bad_values(names, k, values):
    """Return the names whose value is not finite or beyond +-MAX_MAGNITUDE."""
    values = values.tolist()
    if all(-MAX_MAGNITUDE <= v <= MAX_MAGNITUDE for v in values):   # NaN compares False
        return []
    return [names[kk] for kk, v in zip(k.tolist(), values)
            if not -MAX_MAGNITUDE <= v <= MAX_MAGNITUDE]


def bad_stamp(t):
    """Return why a time t (seconds) is unusable, or None."""
    if not (math.isfinite(t) and abs(t) <= MAX_STAMP):
        return Dropped('stamp', f'stamp {t} s is not finite or beyond +-{MAX_STAMP:g} s')
    return None


class InputTracker:
    """Latest r, r_dot and xi of one chain, with velocity estimation and staleness."""

    def __init__(self, config, previous=None):
        """
        Start empty, or carry over what ``previous`` knew of same-named joints.

        :param config: :class:`~planar_kinematics.pipeline.parameters.Config`
        :param previous: an :class:`InputTracker` of an earlier config, or None
        """
        self.config = config
        names = config.chain.joint_names
        self.joint_index = {name: j for j, name in enumerate(names)}
        n = len(names)
        self.r = np.zeros(n)
        self.r_dot = np.zeros(n)
        self.has_r = np.zeros(n, dtype=bool)
        self.has_r_dot = np.zeros(n, dtype=bool)
        self.stamp = np.full(n, -math.inf)
        self.xi = None
        self.xi_time = None
        self.complete = n == 0
        self.latest = -math.inf   # the newest accepted JointState time
        self.jumped = None        # seconds the last JointState jumped back, else None
        self.ignored = False      # the last JointState named no chain joint
        self._saved = None
        if previous is not None:
            for name, j in self.joint_index.items():
                k = previous.joint_index.get(name)
                if k is not None:
                    self.r[j], self.r_dot[j] = previous.r[k], previous.r_dot[k]
                    self.has_r[j], self.has_r_dot[j] = previous.has_r[k], previous.has_r_dot[k]
                    self.stamp[j] = previous.stamp[k]
            self.xi, self.xi_time = previous.xi, previous.xi_time
            self.complete = bool(self.has_r.all() and self.has_r_dot.all())
            self.latest = previous.latest

    def joint_state(self, t, names, positions, velocities):
        """
        Take one JointState; return None, or the reason it was dropped.

        Names not in the chain are ignored.  Without a velocity array the rate
        is estimated from this and the previous stamped position of each joint
        (when joint_states.estimate_velocity), or taken as zero.  A stamp more
        than TIME_JUMP_TOLERANCE before the newest one first forgets every
        input stamped after it (``jumped`` then holds by how many seconds).

        :param t: the message's time in seconds
        :param names: joint names
        :param positions: one per name
        :param velocities: one per name, or empty
        """
        self.jumped = None
        self.ignored = False
        if len(positions) != len(names):
            return Dropped('positions', f'{len(names)} names but {len(positions)} positions: '
                                        'name/position length mismatch')
        if len(velocities) not in (0, len(names)):
            return Dropped('velocities', f'{len(names)} names but {len(velocities)} velocities')
        if len(set(names)) != len(names):
            duplicates = sorted({name for name in names if names.count(name) > 1})
            return Dropped('duplicates', f'duplicate joint names {duplicates}')
        chain_joints = [(self.joint_index[name], k) for k, name in enumerate(names)
                        if name in self.joint_index]
        if not chain_joints:
            # Another driver's joints: nothing of the chain changed, and its stamp
            # (unchecked) must not become the time of an update or of the odometry.
            self.ignored = True
            return None
        reason = bad_stamp(t)
        if reason is not None:
            return reason
        j, k = (np.array(a, dtype=int) for a in zip(*chain_joints))
        r = np.asarray(positions, dtype=float)[k]
        bad = _bad_values(names, k, r)
        if bad:
            return Dropped('position', f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) '
                                       f'position of {bad}')
        r_dot = None
        if len(velocities):
            r_dot = np.asarray(velocities, dtype=float)[k]
            bad = _bad_values(names, k, r_dot)
            if bad:
                return Dropped('velocity', f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) '
                                           f'velocity of {bad}')
        saved = self._state()
        if t < self.latest - TIME_JUMP_TOLERANCE:
            jumped = self.latest - t
            self.forget_after(t + TIME_JUMP_TOLERANCE)
        else:
            jumped = None
        reason = self._take(t, names, j, k, r, r_dot)
        if reason is not None:
            self._restore(saved)    # dropped whole, the reset too
            return reason
        self._saved, self.jumped = saved, jumped
        return None

    def _take(self, t, names, j, k, r, r_dot):
        """Estimate the rates if needed and store the values; return None or why dropped."""
        if r_dot is not None:
            has_r_dot = np.ones(len(j), dtype=bool)
        elif self.config.estimate_velocity:
            dt = t - self.stamp[j]
            known = self.has_r[j]
            if np.any(known & (dt <= 0.0)):
                bad = [names[kk] for kk, ok in zip(k, known & (dt <= 0.0)) if ok]
                return Dropped('stamp', f'stamp {t:.9f} s is not after the previous one of '
                                        f'{bad}: cannot estimate velocity')
            with np.errstate(over='ignore', invalid='ignore'):
                r_dot = np.where(known, (r - self.r[j]) / np.where(known, dt, 1.0), 0.0)
            bad = _bad_values(names, k, r_dot)
            if bad:
                return Dropped('velocity', f'estimated velocity of {bad} overflows (beyond '
                                           f'+-{MAX_MAGNITUDE:g})')
            has_r_dot = known
        else:
            r_dot = np.zeros(len(j))
            has_r_dot = np.ones(len(j), dtype=bool)
        self.r[j], self.stamp[j], self.has_r[j] = r, t, True
        self.r_dot[j] = r_dot
        self.has_r_dot[j] |= has_r_dot
        if not self.complete:
            self.complete = bool(self.has_r.all() and self.has_r_dot.all())
        self.latest = max(self.latest, t)
        return None

    def _state(self):
        return (self.r.copy(), self.r_dot.copy(), self.has_r.copy(), self.has_r_dot.copy(),
                self.stamp.copy(), self.complete, self.latest, self.xi, self.xi_time)

    def _restore(self, state):
        (self.r, self.r_dot, self.has_r, self.has_r_dot, self.stamp, self.complete,
         self.latest, self.xi, self.xi_time) = state

    def rollback(self):
        """Undo the last accepted joint state (its result was unusable): drop it whole."""
        if self._saved is not None:
            self._restore(self._saved)
            self._saved = None
        self.jumped = None

    def forget_after(self, t):
        """
        Forget every input stamped after t: time went back to before them.

        Inputs already stamped at (or before) t stay in use, such as the body
        twist that arrived just before the JointState revealing the jump.
        """
        late = self.stamp > t
        self.has_r[late] = self.has_r_dot[late] = False
        self.stamp[late] = -math.inf
        if self.xi_time is not None and self.xi_time > t:
            self.xi = self.xi_time = None
        self.complete = bool(self.has_r.all() and self.has_r_dot.all())
        self.latest = float(self.stamp.max()) if len(self.stamp) else -math.inf
        self._saved = None

    def missing(self):
        """Return the chain joints that still lack a position or a velocity."""
        return [name for name, j in self.joint_index.items()
                if not (self.has_r[j] and self.has_r_dot[j])]

    def stale(self, timeout):
        """
        Return (name, age in s) of each joint last stamped more than timeout before the newest.

        :param timeout: joint_states.timeout in seconds
        """
        if not len(self.stamp) or self.latest - self.stamp.min() <= timeout:
            return []
        age = self.latest - self.stamp
        return [(name, float(age[j])) for name, j in self.joint_index.items()
                if age[j] > timeout]

    def body_twist(self, t, xi):
        """
        Take one body twist (v_x, v_y, omega); return None or why it was dropped.

        :param t: the message's time in seconds
        :param xi: three numbers
        """
        if not all(math.isfinite(v) and abs(v) <= MAX_MAGNITUDE for v in xi):
            return Dropped('twist', f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) component '
                                    f'in {tuple(xi)}; the previous twist stays in use')
        reason = bad_stamp(t)
        if reason is not None:
            return Dropped('twist', f'{reason}; the previous twist stays in use')
        self.xi = np.array(xi, dtype=float)
        self.xi_time = t
        return None

    def twist_at(self, t):
        """Return the twist to use at time t, or None when there is no fresh one."""
        if self.xi is not None and abs(t - self.xi_time) <= self.config.twist_timeout:
            return self.xi
        if self.config.assume_zero:
            return np.zeros(3)
        return None

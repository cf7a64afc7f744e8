"""
The latest joint values and body twist, checked message by message.

Pure Python/numpy, shared by the node and the bag tool so that both answer the
same input stream the same way.  A message that is bad in any way is dropped
whole, with a :class:`~planar_kinematics.pipeline.errors.Rejected` saying why; the
state is then as if it never arrived.
Times are seconds (a message's stamp, or the receiver's clock where the stamp
is zero).

Bad input: a value that is not finite or beyond +-:data:`MAX_MAGNITUDE` (no
joint, rate or velocity is that large, and products of such values overflow), or
a stamp that is not finite or beyond +-:data:`MAX_STAMP`, drops the message.
A NaN velocity is not bad: it says that this joint has no velocity (ros2_control's
joint_state_broadcaster sends NaN for a joint without a velocity state
interface), and its rate is estimated from its positions like that of a message
without a velocity array, while the finite rates of the others are kept.  A NaN
position still drops the message (there is nothing to estimate from).

Rates estimated from positions (joint_states.velocity_estimator, one estimator
of :mod:`planar_kinematics.core.rate_estimators` per joint) come with their
variance, which replaces joint_states.velocity_variance for that joint in the
propagated covariances (``r_dot_variance_list``).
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
from operator import itemgetter
import statistics

import numpy as np
from planar_kinematics.core.bounds import in_bounds, MAX_MAGNITUDE, MAX_STAMP
from planar_kinematics.core.rate_estimators import ESTIMATORS
from planar_kinematics.pipeline.config.parameters import CONNECTION, TOPIC
from planar_kinematics.pipeline.errors import DROPPED, Rejected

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
    if config.chain.mobile and config.twist.source == TOPIC:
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


def _bad_values(names, k, values):
    """
    Return the names whose value is not finite or beyond +-MAX_MAGNITUDE.

    :param names: the message's names
    :param k: the message index of each value
    :param values: floats, one per index in k (at least one)
    """
    if in_bounds(values):
        return []
    return [names[kk] for kk, v in zip(k, values) if not -MAX_MAGNITUDE <= v <= MAX_MAGNITUDE]


def _missing_rates(names, k, r, r_dot):
    """
    Return (r_dot, the indices of its NaN rates); refuse a message out of bounds.

    NaN is a joint without a velocity (ros2_control): to be estimated; +-inf and
    huge rates, and any position out of bounds (NaN too), drop the message.  All
    NaN: (None, None), as without a velocity array.

    :param k: the message index of each value
    :raises Rejected: :data:`DROPPED`, kind ``'position'`` or ``'velocity'``
    """
    bad = _bad_values(names, k, r)
    if bad:
        raise Rejected(DROPPED, f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) position '
                                f'of {bad}', 'position')
    bad = [names[kk] for kk, v in zip(k, r_dot)
           if v == v and not -MAX_MAGNITUDE <= v <= MAX_MAGNITUDE]
    if bad:
        raise Rejected(DROPPED, f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) velocity '
                                f'of {bad}', 'velocity')
    missing = [i for i, v in enumerate(r_dot) if v != v]
    return (None, None) if len(missing) == len(r_dot) else (r_dot, missing)


def bad_stamp(t):
    """Return why a time t (seconds) is unusable, or None."""
    if not (math.isfinite(t) and abs(t) <= MAX_STAMP):
        return f'stamp {t} s is not finite or beyond +-{MAX_STAMP:g} s'
    return None


class _NameMap:
    """
    What one JointState's names mean for the chain, kept while the next ones are equal.

    ``j`` and ``k`` are the chain and message indices of the chain joints named,
    in message order; ``pick`` takes their values out of a message's array (None:
    every value, in order); ``whole`` says they are every chain joint in chain order.
    """

    __slots__ = ('key', 'duplicates', 'j', 'k', 'pick', 'whole')

    def __init__(self, names, joint_index):
        # A copy (a tuple cannot change): a caller that refills one list in place
        # must not find the map of its old names.  Other sequences are never matched.
        self.key = names if type(names) is tuple else list(names) if type(names) is list \
            else None
        self.duplicates = len(set(names)) != len(names)
        pairs = [(joint_index[name], k) for k, name in enumerate(names) if name in joint_index]
        self.j = tuple(j for j, _ in pairs)
        self.k = tuple(k for _, k in pairs)
        if self.k == tuple(range(len(names))) or not self.k:   # every value, or none used
            self.pick = None
        elif len(self.k) == 1:
            self.pick = itemgetter(slice(self.k[0], self.k[0] + 1))   # still a sequence
        else:
            self.pick = itemgetter(*self.k)
        self.whole = self.pick is None and self.j == tuple(range(len(joint_index)))

    def matches(self, names):
        """Return True when names are those this map was made of."""
        return names is self.key or (type(names) is type(self.key) and names == self.key)


def _scatter(values, j, new):
    """Return a copy of the list values with values[j[i]] = new[i]."""
    values = values.copy()
    for jj, v in zip(j, new):
        values[jj] = v
    return values


def _array_of(attribute, dtype, doc):
    """Return a read-only property: the list ``attribute`` as a new numpy array."""
    return property(lambda self: np.array(getattr(self, attribute), dtype=dtype), doc=doc)


class InputTracker:
    """
    Latest r, r_dot and xi of one chain, with velocity estimation and staleness.

    The state is kept in plain Python lists (``r_list``, ``r_dot_list``,
    ``has_r_list``, ``has_r_dot_list``, ``stamp_list``, ``xi_list``,
    ``r_dot_variance_list``, the rate estimators' ``estimate_list``), the
    per-message path: each is replaced, never changed in place, so a list read
    once stays valid and a rollback restores references.  ``r``, ``r_dot``,
    ``has_r``, ``has_r_dot``, ``stamp`` and ``xi`` are numpy copies of them.
    """

    def __init__(self, config, previous=None):
        """
        Start empty, or carry over what ``previous`` knew of same-named joints.

        :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
        :param previous: an :class:`InputTracker` of an earlier config, or None
        """
        self.config = config
        names = config.chain.joint_names
        self.joint_index = {name: j for j, name in enumerate(names)}
        n = len(names)
        self.r_list = [0.0] * n
        self.r_dot_list = [0.0] * n
        self.has_r_list = [False] * n
        self.has_r_dot_list = [False] * n
        self.stamp_list = [-math.inf] * n
        # The variance of each rate: joint_states.velocity_variance for given rates (this
        # very list while every rate is given), the estimator's for estimated ones.
        self._given_variance = list(config.joint_states.velocity_variance) or [0.0] * n
        self.r_dot_variance_list = self._given_variance
        self.estimator = ESTIMATORS[config.joint_states.velocity_estimator]
        self.estimate_list = [None] * n   # each joint's estimator state
        self.xi_list = None
        self.xi_time = None
        self.complete = n == 0
        self.latest = -math.inf   # the newest accepted JointState time
        self.jumped = None        # seconds the last JointState jumped back, else None
        self.ignored = False      # the last JointState named no chain joint
        self._saved = None
        self._names = _NameMap((), self.joint_index)
        if previous is not None:
            for name, j in self.joint_index.items():
                k = previous.joint_index.get(name)
                if k is not None:
                    self.r_list[j], self.r_dot_list[j] = previous.r_list[k], previous.r_dot_list[k]
                    self.has_r_list[j] = previous.has_r_list[k]
                    self.has_r_dot_list[j] = previous.has_r_dot_list[k]
                    self.stamp_list[j] = previous.stamp_list[k]
                    if previous.estimator is self.estimator:
                        self.estimate_list[j] = previous.estimate_list[k]
            self.xi_list, self.xi_time = previous.xi_list, previous.xi_time
            self.complete = all(self.has_r_list) and all(self.has_r_dot_list)
            self.latest = previous.latest

    r = _array_of('r_list', float, 'The joint values, a new (n,) array.')
    r_dot = _array_of('r_dot_list', float, 'The joint rates, a new (n,) array.')
    has_r = _array_of('has_r_list', bool, 'Which joints have a value, a new (n,) bool array.')
    has_r_dot = _array_of('has_r_dot_list', bool,
                          'Which joints have a rate, a new (n,) bool array.')
    stamp = _array_of('stamp_list', float,
                      "Each joint's last stamp in seconds (-inf: none), a new (n,) array.")

    @property
    def xi(self):
        """Return the latest body twist (v_x, v_y, omega), a new array, or None."""
        return None if self.xi_list is None else np.array(self.xi_list, dtype=float)

    def joint_state(self, t, names, positions, velocities):
        """
        Take one JointState, or refuse it whole (nothing of it is kept).

        Names not in the chain are ignored.  Without a velocity array, or
        for a joint whose velocity is NaN, the rate is estimated from the
        joint's stamped positions by joint_states.velocity_estimator (when
        joint_states.estimate_velocity), or taken as zero.  A stamp more
        than TIME_JUMP_TOLERANCE before the newest one first forgets every
        input stamped after it (``jumped`` then holds by how many seconds).

        :param t: the message's time in seconds
        :param names: joint names (a list or tuple)
        :param positions: one number per name (a sequence or an array)
        :param velocities: one number per name, or empty
        :raises Rejected: :data:`DROPPED`, its kind saying what was wrong
        """
        self.jumped = self._saved = None
        self.ignored = False
        if len(positions) != len(names):
            raise Rejected(DROPPED, f'{len(names)} names but {len(positions)} positions: '
                                    'name/position length mismatch', 'positions')
        if len(velocities) not in (0, len(names)):
            raise Rejected(DROPPED, f'{len(names)} names but {len(velocities)} velocities',
                           'velocities')
        seen = self._names
        if not seen.matches(names):
            seen = self._names = _NameMap(names, self.joint_index)
        if seen.duplicates:
            duplicates = sorted({name for name in names if names.count(name) > 1})
            raise Rejected(DROPPED, f'duplicate joint names {duplicates}', 'duplicates')
        if not seen.j:
            # Another driver's joints: nothing of the chain changed, and its stamp
            # (unchecked) must not become the time of an update or of the odometry.
            self.ignored = True
            return None
        if not -MAX_STAMP <= t <= MAX_STAMP:   # nan fails it too
            raise Rejected(DROPPED, bad_stamp(t), 'stamp')
        pick = seen.pick
        r = list(map(float, positions if pick is None else pick(positions)))
        r_dot = missing = None
        if len(velocities):
            r_dot = list(map(float, velocities if pick is None else pick(velocities)))
        if not in_bounds(r if r_dot is None else r + r_dot):
            r_dot, missing = _missing_rates(names, seen.k, r, r_dot)
        saved = self._state()
        if t < self.latest - TIME_JUMP_TOLERANCE:
            jumped = self.latest - t
            self.forget_after(t + TIME_JUMP_TOLERANCE)
        else:
            jumped = None
        try:
            self._take(t, names, seen, r, r_dot, missing)
        except Rejected:
            self._restore(saved)    # dropped whole, the reset too
            raise
        self._saved, self.jumped = saved, jumped

    def _take(self, t, names, seen, r, r_dot, missing):
        """Estimate the rates if needed and store the values, or raise :class:`Rejected`."""
        j = seen.j
        rated = None   # which joints of the message have a rate now: None, all
        variance = None   # the variance of each rate of the message: None, the given ones
        estimate = None   # (chain index, estimator state) of each rate estimated
        t_s = float(t)
        if r_dot is None or missing is not None:
            which = range(len(j)) if r_dot is None else missing
            if self.config.joint_states.estimate_velocity:
                rates, variances, rated_which, estimate = self._estimate(t, names, seen, r,
                                                                         which)
            else:
                rates, variances, rated_which = [0.0] * len(which), None, None
            if r_dot is None:
                r_dot, rated, variance = rates, rated_which, variances
            else:
                r_dot = r_dot.copy()
                for i, v in zip(which, rates):
                    r_dot[i] = v
                if rated_which is not None:
                    rated = [True] * len(j)
                    variance = [self._given_variance[jj] for jj in j]
                    for i, ok, var in zip(which, rated_which, variances):
                        rated[i], variance[i] = ok, var
        self._store(t_s, seen, r, r_dot, rated, variance, estimate)
        if t > self.latest:
            self.latest = t

    def _estimate(self, t, names, seen, r, which):
        """
        Return (rates, variances, rated, [(j, state)]) of the message indices which, or refuse.

        A joint with no earlier position has no rate yet (0.0, not rated).
        """
        j, k, t_s = seen.j, seen.k, float(t)
        r_old, stamp, has_r = self.r_list, self.stamp_list, self.has_r_list
        late = [names[k[i]] for i in which if has_r[j[i]] and t_s - stamp[j[i]] <= 0.0]
        if late:
            raise Rejected(DROPPED, f'stamp {t:.9f} s is not after the previous one of {late}: '
                                    'cannot estimate velocity', 'stamp')
        step, states, given = self.estimator.step, self.estimate_list, self._given_variance
        rates, variances, rated, estimate = [], [], [], []
        for i in which:
            jj = j[i]
            if has_r[jj]:
                # A float division that overflows gives +-inf (no exception): caught below.
                state, rate, var = step(states[jj], t_s, r[i], stamp[jj], r_old[jj])
                estimate.append((jj, state))
            else:
                rate, var = 0.0, given[jj]
            rates.append(rate)
            variances.append(var)
            rated.append(has_r[jj])
        bad = [names[k[i]] for i, v in zip(which, rates)
               if not -MAX_MAGNITUDE <= v <= MAX_MAGNITUDE]
        if bad:
            raise Rejected(DROPPED, f'estimated velocity of {bad} overflows (beyond '
                                    f'+-{MAX_MAGNITUDE:g})', 'velocity')
        return rates, variances, rated, estimate

    def _store(self, t_s, seen, r, r_dot, rated, variance, estimate):
        """Store one message's values, rates and their variances (None: the given ones)."""
        j = seen.j
        if seen.whole:
            self.r_list, self.r_dot_list = r, r_dot
            self.stamp_list = [t_s] * len(j)
        else:
            self.r_list = _scatter(self.r_list, j, r)
            self.r_dot_list = _scatter(self.r_dot_list, j, r_dot)
            self.stamp_list = _scatter(self.stamp_list, j, [t_s] * len(j))
        if variance is not None:
            self.r_dot_variance_list = _scatter(self.r_dot_variance_list, j, variance)
        elif self.r_dot_variance_list is not self._given_variance:
            self.r_dot_variance_list = self._given_variance if seen.whole else _scatter(
                self.r_dot_variance_list, j, [self._given_variance[jj] for jj in j])
        if estimate:
            self.estimate_list = _scatter(self.estimate_list, *zip(*estimate))
        if not self.complete:   # complete: every has_r and has_r_dot is True already
            self.has_r_list = _scatter(self.has_r_list, j, [True] * len(j))
            has_r_dot = self.has_r_dot_list
            self.has_r_dot_list = _scatter(has_r_dot, j, [True] * len(j) if rated is None else
                                           [has_r_dot[jj] or ok for jj, ok in zip(j, rated)])
            self.complete = all(self.has_r_list) and all(self.has_r_dot_list)

    def _state(self):
        # References suffice: the lists are replaced, never changed in place.
        return (self.r_list, self.r_dot_list, self.has_r_list, self.has_r_dot_list,
                self.stamp_list, self.complete, self.latest, self.xi_list, self.xi_time,
                self.r_dot_variance_list, self.estimate_list)

    def _restore(self, state):
        (self.r_list, self.r_dot_list, self.has_r_list, self.has_r_dot_list, self.stamp_list,
         self.complete, self.latest, self.xi_list, self.xi_time, self.r_dot_variance_list,
         self.estimate_list) = state

    def rollback(self):
        """Undo the last joint_state call, if it was taken (its result was unusable)."""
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
        late = [s > t for s in self.stamp_list]
        self.has_r_list = [ok and not x for ok, x in zip(self.has_r_list, late)]
        self.has_r_dot_list = [ok and not x for ok, x in zip(self.has_r_dot_list, late)]
        self.stamp_list = [-math.inf if x else s for s, x in zip(self.stamp_list, late)]
        if self.xi_time is not None and self.xi_time > t:
            self.xi_list = self.xi_time = None
        self.complete = all(self.has_r_list) and all(self.has_r_dot_list)
        self.latest = max(self.stamp_list) if self.stamp_list else -math.inf
        self._saved = None

    def missing(self):
        """Return the chain joints that still lack a position or a velocity."""
        return [name for name, j in self.joint_index.items()
                if not (self.has_r_list[j] and self.has_r_dot_list[j])]

    def stale(self, timeout):
        """
        Return (name, age in s) of each joint last stamped more than timeout before the newest.

        :param timeout: joint_states.timeout in seconds
        """
        stamp = self.stamp_list
        if not stamp or self.latest - min(stamp) <= timeout:
            return []
        return [(name, float(self.latest - stamp[j])) for name, j in self.joint_index.items()
                if self.latest - stamp[j] > timeout]

    def body_twist(self, t, xi):
        """
        Take one body twist (v_x, v_y, omega), or raise :class:`Rejected` (kind ``'twist'``).

        :param t: the message's time in seconds
        :param xi: three numbers
        """
        if not all(math.isfinite(v) and abs(v) <= MAX_MAGNITUDE for v in xi):
            raise Rejected(DROPPED, f'non-finite or huge (beyond +-{MAX_MAGNITUDE:g}) component '
                                    f'in {tuple(xi)}; the previous twist stays in use', 'twist')
        reason = bad_stamp(t)
        if reason is not None:
            raise Rejected(DROPPED, f'{reason}; the previous twist stays in use', 'twist')
        self.xi_list = [float(v) for v in xi]
        self.xi_time = t

    def twist_at(self, t):
        """Return the twist (a list of 3 floats) to use at time t, or None when none is fresh."""
        if self.xi_list is not None and abs(t - self.xi_time) <= self.config.twist.timeout:
            return self.xi_list
        if self.config.twist.assume_zero:
            return [0.0, 0.0, 0.0]
        return None

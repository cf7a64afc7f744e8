"""
The node's health, counted without rclpy: what /diagnostics reports every diagnostics.period.

The node tells a :class:`Health` about every input, every update's outcome and
compute time, and every message it publishes; :meth:`Health.report` sums up
the window since the previous report into a :class:`Report` (level, one-line
message, key/value pairs) that :func:`planar_kinematics.ros.messages.diagnostic_array`
turns into a diagnostic_msgs/DiagnosticArray.  Times are seconds of one
monotonic clock, passed in, so the rules are tested with made-up times.

Every message taken gets one outcome, counted by input so that they add up to
what arrived: a joint_states message is answered (its update published),
ignored (:data:`IGNORED_KINDS`: it names no chain joint, or no chain is known
yet) or dropped by kind; a body_twist is taken or dropped by kind; a
robot_description is accepted, refused or ignored (unchanged, or the parameter
is in use).

Levels, the first rule that applies:

- ERROR (the watchdog): joint_states arrive (one within the last
  ``max(ERROR_AFTER, joint_states.timeout)`` s) but none was answered for longer
  than ``joint_states.timeout``; the message names the last drop and its reason,
  or says how many arrived unanswered;
- WARN: no joint_states for ``ERROR_AFTER`` s (or none yet); an input is stale
  (joint_states older than ``joint_states.timeout``, body_twist, where it is
  subscribed, older than ``twist.timeout``); a message was dropped or an
  update not published in the window; or the window holds a gap in the
  joint_states stream (an interval between stamps longer than
  :data:`~planar_kinematics.pipeline.runtime.inputs.GAP_FACTOR` median periods: at
  least one message missed), the odometry, when on, having crossed it;
- OK otherwise.

Only subscribed inputs are judged: with ``twist.source: connection`` there is
no body_twist, and none is reported stale.
"""

from collections import Counter, deque, namedtuple
import math

OK, WARN, ERROR = 0, 1, 2           # diagnostic_msgs/DiagnosticStatus levels
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR'}
ERROR_AFTER = 1.0   # s without any joint_states that counts as "no joint_states"
# Not answering these is no fault: another driver's joints, or no chain yet (urdf).
NOT_THIS_CHAIN = 'joint_states/not_this_chain'
NO_CHAIN_YET = 'joint_states/no_chain_yet'
IGNORED_KINDS = frozenset({NOT_THIS_CHAIN, NO_CHAIN_YET})
# StallWatch: a reliable input silent this long (its timeout, but at least STALL_PERIODS
# of the longest of its last STALL_GAPS gaps between messages, and at most STALL_MAX_WAIT
# s) while a publisher is matched is listened to best effort; a stall is what the listener
# hears at least STALL_HEARD times over STALL_HEARD_FOR s while the input hears nothing.
STALL_MAX_WAIT = 5.0
STALL_PERIODS = 3.0
STALL_GAPS = 8
STALL_HEARD = 2
STALL_HEARD_FOR = 0.1
LISTEN, STOP_LISTENING, SUBSCRIBE_AGAIN = 'listen', 'stop listening', 'subscribe again'

Report = namedtuple('Report', ['level', 'message', 'values'])
Report.__doc__ = """\
One report: ``level`` (OK, WARN or ERROR), ``message`` (one line) and ``values``
(list of (key, value string) pairs, in a fixed order).
"""


def _age(now, then):
    return math.inf if then is None else now - then


def _seconds(value):
    return 'never' if value is None or not math.isfinite(value) else f'{value:.3f}'


class Health:
    """Counters and last times of one node, cumulative and per report window."""

    def __init__(self, now, mobile=True, joint_timeout=0.5, twist_timeout=0.5):
        """
        Start counting at ``now``.

        :param mobile: whether body_twist is an input
        :param joint_timeout: s after which joint_states are stale
        :param twist_timeout: s after which body_twist is stale
        """
        self.configure(mobile, joint_timeout, twist_timeout)
        self.published_total = 0
        self.updates_total = 0
        self.dropped_total = Counter()
        # Outcomes of every message taken, by input; the node counts the arrivals itself.
        self.joint_states_received = 0
        self.answered_total = 0
        self.ignored_total = Counter()
        self.body_twists_received = 0
        self.body_twists_taken = 0
        self.descriptions = Counter()   # robot_description: accepted, refused, ignored
        self.resubscribed = Counter()   # input -> times subscribed again after a silence
        # The watchdog: joint states since the last answered one, the first one's time,
        # and the last drop (kind, reason) among them.
        self.unanswered = 0
        self.unanswered_since = None
        self.last_drop = None
        self.last_joint_state = None
        self.last_body_twist = None
        self.last_body_twist_arrival = None   # taken or dropped
        self.last_output = None         # monotonic time of the last published message
        self.last_output_stamp = None   # its header stamp, in seconds
        # The physics model's last shape that did not fix xi (wheeled), as its one line.
        self.last_singular_shape = None
        self.gaps_total = 0             # gaps in the joint_states stream
        self.missed_total = 0           # messages missed in them (estimated)
        self.longest_gap = 0.0          # s between the stamps on both sides
        self.odometry_gaps = 0          # gaps the odometry integrated across
        self.last_gap = None
        self._start_window(now)

    def configure(self, mobile, joint_timeout, twist_timeout):
        """Take a new configuration's inputs and timeouts; the counts go on."""
        self.mobile = mobile
        self.joint_timeout = joint_timeout
        self.twist_timeout = twist_timeout

    def _start_window(self, now):
        self.window_start = now
        self.joint_states = 0
        self.body_twists = 0
        self.published = 0
        self.dropped = Counter()
        self.gaps = 0
        self.missed = 0
        self.window_odometry_gaps = 0
        # A sum, a count and a maximum, not a list: with diagnostics.enabled false no
        # report ever starts a new window, and a list would grow by one float per message.
        self.compute_sum = 0.0
        self.compute_count = 0
        self.compute_max = 0.0

    def joint_state(self, now, outcome=None, compute_time=None, reason=None):
        """
        Count one joint_states message and its outcome.

        :param outcome: None (answered: its update published), one of
            :data:`IGNORED_KINDS`, or the kind of drop that kept it from being
            published (e.g. ``joint_states/length``, ``stale``, ``non_finite``)
        :param compute_time: seconds the update took, or None
        :param reason: what says why it was dropped (its ``str`` is one line), kept
            unformatted for the watchdog's message
        """
        self.joint_states += 1
        self.last_joint_state = now
        self.updates_total += 1
        if outcome is None:
            self.answered_total += 1
            self.unanswered = 0
        else:
            if not self.unanswered:
                self.unanswered_since = now
            self.unanswered += 1
            if outcome in IGNORED_KINDS:
                self.ignored_total[outcome] += 1
            else:
                self.dropped[outcome] += 1
                self.dropped_total[outcome] += 1
                self.last_drop = (outcome, reason)
        if compute_time is not None:
            self.compute_sum += compute_time
            self.compute_count += 1
            if compute_time > self.compute_max:
                self.compute_max = compute_time

    def body_twist(self, now, dropped=None, reason=None):
        """Count one body_twist message; ``dropped`` the kind when it was dropped."""
        self.body_twists += 1
        self.last_body_twist_arrival = now
        if dropped is None:
            self.last_body_twist = now
            self.body_twists_taken += 1
        else:
            self.dropped[dropped] += 1
            self.dropped_total[dropped] += 1

    def gap(self, gap, odometry=False):
        """
        Count one gap in the joint_states stream.

        :param gap: :class:`~planar_kinematics.pipeline.runtime.inputs.Gap`
        :param odometry: whether the odometry integrated across it
        """
        self.gaps += 1
        self.missed += gap.missed
        self.gaps_total += 1
        self.missed_total += gap.missed
        self.longest_gap = max(self.longest_gap, gap.end - gap.start)
        self.last_gap = gap
        if odometry:
            self.odometry_gaps += 1
            self.window_odometry_gaps += 1

    def description(self, outcome):
        """Count one robot_description message: ``accepted``, ``refused`` or ``ignored``."""
        self.descriptions[outcome] += 1

    def published_message(self, now, stamp, count=1):
        """Count ``count`` published messages of one update stamped ``stamp`` seconds."""
        self.published += count
        self.published_total += count
        self.last_output = now
        self.last_output_stamp = stamp

    def stale_inputs(self, now):
        """Return the names of the stale inputs (never received counts as stale)."""
        stale = []
        if _age(now, self.last_joint_state) > self.joint_timeout:
            stale.append('joint_states')
        if self.mobile and _age(now, self.last_body_twist) > self.twist_timeout:
            stale.append('body_twist')
        return stale

    def watchdog(self, now):
        """Return the ERROR line when joint_states arrive but none is answered, else None."""
        input_age = _age(now, self.last_joint_state)
        if not self.unanswered or input_age > max(ERROR_AFTER, self.joint_timeout):
            return None
        silent = now - self.unanswered_since
        if silent <= self.joint_timeout:
            return None
        text = (f'no update in {silent:.1f} s while {self.unanswered} joint_states arrived '
                f'(joint_states.timeout {self.joint_timeout:g} s)')
        if self.last_drop is None:
            ignored = ', '.join(f'{count} {kind}' for kind, count in
                                sorted(self.ignored_total.items()))
            return text + (f'; ignored so far: {ignored}' if ignored else '')
        kind, reason = self.last_drop
        return text + f'; the last dropped: {kind}' + (f': {reason}' if reason else '')

    def level(self, now):
        """Return (level, one-line reason) by the rules of the module docstring."""
        input_age = _age(now, self.last_joint_state)
        silent = self.watchdog(now)
        if silent is not None:
            return ERROR, silent
        if input_age > ERROR_AFTER:
            if self.last_joint_state is None:
                return WARN, 'no joint_states received yet'
            return WARN, f'no joint_states for {input_age:.1f} s'
        stale = self.stale_inputs(now)
        if stale:
            return WARN, 'stale input: ' + ', '.join(stale)
        if self.dropped:
            return WARN, f'not published in the last {now - self.window_start:.1f} s: ' + \
                self._dropped_text()
        if self.gaps:
            gap = self.last_gap
            crossed = ('; the odometry crossed it (pose covariance grown)'
                       if self.window_odometry_gaps else '')
            return WARN, (f'joint_states gap: {self.gaps} in the last '
                          f'{now - self.window_start:.1f} s, about {self.missed} missed; the '
                          f'last {gap.end - gap.start:.3f} s after {gap.start:.3f} s at a median '
                          f'period of {gap.period:.4f} s{crossed}')
        return OK, 'publishing'

    def _dropped_text(self):
        return ', '.join(f'{count} {kind}' for kind, count in sorted(self.dropped.items()))

    def report(self, now):
        """Return the :class:`Report` of the window ending now, and start the next window."""
        level, message = self.level(now)
        window = now - self.window_start
        rate = (lambda count: f'{count / window:.1f}') if window > 0.0 else (lambda count: '0')
        count = self.compute_count
        values = [
            ('joint_states rate (Hz)', rate(self.joint_states)),
            ('body_twist rate (Hz)', rate(self.body_twists) if self.mobile else 'not used'),
            ('messages published', str(self.published_total)),
            ('messages published rate (Hz)', rate(self.published)),
            ('updates', str(self.updates_total)),
            ('dropped', str(sum(self.dropped_total.values()))),
        ]
        values += [(f'dropped: {kind}', str(count))
                   for kind, count in sorted(self.dropped_total.items())]
        values += self._outcome_values()
        values += [
            ('stale inputs', ', '.join(self.stale_inputs(now)) or 'none'),
            ('joint_states gaps', str(self.gaps_total)),
            ('joint_states missed in gaps', str(self.missed_total)),
            ('joint_states longest gap (s)', f'{self.longest_gap:.3f}'),
            ('odometry crossed gaps', str(self.odometry_gaps)),
            ('last output stamp (s)', _seconds(self.last_output_stamp)),
            ('time since last output (s)', _seconds(_age(now, self.last_output))),
            ('compute time mean (ms)',
             f'{1e3 * self.compute_sum / count:.3f}' if count else 'no updates'),
            ('compute time max (ms)', f'{1e3 * self.compute_max:.3f}' if count else 'no updates'),
            ('window (s)', f'{window:.3f}'),
        ]
        if self.last_singular_shape is not None:
            values.append(('last singular shape', self.last_singular_shape))
        self._start_window(now)
        return Report(level, message, values)

    def _outcome_values(self):
        """
        Return the outcome counts of every input: each input's received is the sum of the rest.

        The drops by kind are the ``dropped: <kind>`` values: ``body_twist/...``
        for body_twist, every other kind for joint_states.
        """
        twist_dropped = sum(count for kind, count in self.dropped_total.items()
                            if kind.startswith('body_twist/'))
        joint_dropped = sum(self.dropped_total.values()) - twist_dropped
        values = [
            ('joint_states received', str(self.joint_states_received)),
            ('joint_states answered', str(self.answered_total)),
            ('joint_states ignored', str(sum(self.ignored_total.values()))),
            ('joint_states dropped', str(joint_dropped)),
        ]
        values += [(f'ignored: {kind}', str(count))
                   for kind, count in sorted(self.ignored_total.items())]
        values += [
            ('body_twist received', str(self.body_twists_received)),
            ('body_twist taken', str(self.body_twists_taken)),
            ('body_twist dropped', str(twist_dropped)),
        ]
        values += [(f'robot_description {outcome}', str(self.descriptions[outcome]))
                   for outcome in ('received', 'accepted', 'refused', 'ignored')]
        values += [(f'{topic} subscribed again', str(count))
                   for topic, count in sorted(self.resubscribed.items())]
        return values


class StallWatch:
    """
    Tell a stalled reliable input from a silent one, and say when to subscribe it again.

    rmw_fastrtps (Fast DDS 2.14) writes a 0-byte serialized message as a DATA
    submessage whose payload the receiver of every other process rejects as
    invalid, before any reader sees it.  A reliable reader delivers a writer's
    samples in order: it asks for the missing one again and again, the writer
    resends it, and every later sample of that writer waits behind it, never
    reaching a callback, until the writer's history lets it go (KEEP_LAST:
    ``depth`` newer samples; KEEP_ALL: never).  A best-effort reader does not
    wait, and a new reliable reader is matched afresh (volatile: only samples
    written after the match), which ends the stall.

    So when the input has been silent for its timeout while a publisher is
    matched, the node listens to the topic best effort (:data:`LISTEN`); if the
    listener hears the topic (:data:`STALL_HEARD` messages over
    :data:`STALL_HEARD_FOR` s) while the input still hears nothing, the input is
    stalled: :data:`SUBSCRIBE_AGAIN`.  If the input speaks, or loses its
    publishers, :data:`STOP_LISTENING`.  A silent publisher costs nothing but the
    idle listener, and nothing is ever lost that was not already held back.
    A timeout shorter than the stream's period (allowed: every joint in one
    message is never stale) would find a healthy stream silent between its
    messages, so the wait is at least :data:`STALL_PERIODS` of the gaps seen.
    """

    def __init__(self, now, timeout):
        """
        Start watching at ``now`` (the subscription's creation).

        :param timeout: s of silence before listening
        """
        self.timeout = timeout
        self.since = now
        self._last, self._gaps = None, deque(maxlen=STALL_GAPS)
        self.listening = None   # when the listener was made, or None
        self.heard = 0
        self.first_heard = None

    def wait(self):
        """Return the s of silence before listening: the timeout, floored by the gaps seen."""
        floor = STALL_PERIODS * max(self._gaps, default=0.0)
        return min(max(self.timeout, floor), STALL_MAX_WAIT)

    def listened(self, now):
        """Count one message the listener heard."""
        self.heard += 1
        if self.first_heard is None:
            self.first_heard = now

    def check(self, now, last_message, publishers, listener_publishers=0, timeout=None):
        """
        Return what to do now: None, LISTEN, STOP_LISTENING or SUBSCRIBE_AGAIN.

        After :data:`SUBSCRIBE_AGAIN` the listener goes too; the new subscription
        gets a new StallWatch.

        :param last_message: monotonic time of the input's last message, or None
        :param publishers: how many publishers the input's subscription is matched with
        :param listener_publishers: how many the listener is matched with: when more
            (best-effort publishers, which a reliable subscription cannot match), what
            it hears may be theirs, and no stall is concluded
        :param timeout: the input's timeout now, if it changed (a parameter set)
        """
        if timeout is not None:
            self.timeout = timeout
        if last_message is not None and last_message != self._last:
            if self._last is not None:
                self._gaps.append(last_message - self._last)
            self._last = last_message
        last = self.since if last_message is None else max(last_message, self.since)
        if self.listening is None:
            if publishers and now - last >= self.wait():
                self.listening, self.heard, self.first_heard = now, 0, None
                return LISTEN
            return None
        if last > self.listening or not publishers:
            self.listening = None
            return STOP_LISTENING
        if (self.heard >= STALL_HEARD and now - self.first_heard >= STALL_HEARD_FOR
                and listener_publishers <= publishers):
            self.listening = None
            return SUBSCRIBE_AGAIN
        return None

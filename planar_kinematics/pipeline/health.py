"""
The node's health, counted without rclpy: what /diagnostics reports once a second.

The node tells a :class:`Health` about every input, every update's outcome and
compute time, and every message it publishes; :meth:`Health.report` sums up
the window since the previous report into a :class:`Report` (level, one-line
message, key/value pairs) that :func:`planar_kinematics.ros.messages.diagnostic_array`
turns into a diagnostic_msgs/DiagnosticArray.  Times are seconds of one
monotonic clock, passed in, so the rules are tested with made-up times.

Levels, the first rule that applies:

- ERROR: joint_states arrive (one within the last ``ERROR_AFTER`` s) but nothing
  was published for ``ERROR_AFTER`` s (or ever, since the first joint_states);
- WARN: no joint_states for ``ERROR_AFTER`` s (or none yet); an input is stale
  (joint_states older than ``joint_states.timeout``, body_twist, where it is
  subscribed, older than ``twist.timeout``); a message was dropped or an
  update not published in the window; or the window holds a gap in the
  joint_states stream (an interval between stamps longer than
  :data:`~planar_kinematics.pipeline.inputs.GAP_FACTOR` median periods: at
  least one message missed), the odometry, when on, having crossed it;
- OK otherwise.

Only subscribed inputs are judged: with ``twist.source: connection`` there is
no body_twist, and none is reported stale.
"""

from collections import Counter, namedtuple
import math

OK, WARN, ERROR = 0, 1, 2           # diagnostic_msgs/DiagnosticStatus levels
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR'}
ERROR_AFTER = 1.0   # s without output while inputs arrive (and without any input) that count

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
        self.last_joint_state = None
        self.last_body_twist = None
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

    def joint_state(self, now, outcome=None, compute_time=None):
        """
        Count one joint_states message and its update.

        :param outcome: None (published) or what kept it from being published
            (e.g. ``joint_states/length``, ``stale``, ``non_finite``)
        :param compute_time: seconds the update took, or None
        """
        self.joint_states += 1
        self.last_joint_state = now
        self.updates_total += 1
        if outcome is not None:
            self.dropped[outcome] += 1
            self.dropped_total[outcome] += 1
        if compute_time is not None:
            self.compute_sum += compute_time
            self.compute_count += 1
            if compute_time > self.compute_max:
                self.compute_max = compute_time

    def body_twist(self, now, dropped=None):
        """Count one body_twist message; ``dropped`` the kind when it was dropped."""
        self.body_twists += 1
        if dropped is None:
            self.last_body_twist = now
        else:
            self.dropped[dropped] += 1
            self.dropped_total[dropped] += 1

    def gap(self, gap, odometry=False):
        """
        Count one gap in the joint_states stream.

        :param gap: :class:`~planar_kinematics.pipeline.inputs.Gap`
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

    def level(self, now):
        """Return (level, one-line reason) by the rules of the module docstring."""
        input_age = _age(now, self.last_joint_state)
        output_age = _age(now, self.last_output)
        if input_age <= ERROR_AFTER and output_age >= ERROR_AFTER:
            silent = ('nothing published yet' if self.last_output is None
                      else f'nothing published for {output_age:.1f} s')
            why = self._dropped_text()
            return ERROR, f'{silent} while joint_states arrive' + (f' ({why})' if why else '')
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

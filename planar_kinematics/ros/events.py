"""
What the node says about the events of an update: one table, as OUTPUTS is for outputs.

Each :class:`~planar_kinematics.pipeline.runtime.update.Event` kind is one :data:`EVENTS`
entry: the kind of warning it is throttled under, its line (formatted only
when not throttled), whether the line is INFO rather than a warning, and what
it counts in the diagnostics (:class:`~planar_kinematics.pipeline.runtime.health.Health`).
Pure Python: the node passes the logger and the clock (:class:`Throttle`).
"""

from collections import namedtuple
import math

from planar_kinematics.pipeline.runtime.health import NOT_THIS_CHAIN
from planar_kinematics.pipeline.runtime.manager import INFO, WARNING
from planar_kinematics.pipeline.runtime.update import (DROPPED, GAP, IGNORED, NON_FINITE,
                                                       ODOMETRY_SKIPPED, OUTSIDE_GRID,
                                                       PUBLISHED, RATES_PENDING, SINGULAR,
                                                       STALE, STALE_JOINTS, TIME_JUMP,
                                                       UNDEFINED_FRAME, WAITING)

Rule = namedtuple('Rule', ['throttle', 'text', 'info', 'count'], defaults=(None, None))
Rule.__doc__ = (
    'How one event kind is told: ``throttle`` the kind of warning (a string, or a function '
    'of the event), ``text`` the event -> its line, ``info`` the event -> whether the line '
    'is INFO (None: a warning), ``count`` (health, event) -> counted in the diagnostics, '
    'or None.')


def _gap_text(event):
    gap = event.value
    return (f'joint_states gap: {gap.end - gap.start:.3f} s between stamps {gap.start:.3f} s '
            f'and {gap.end:.3f} s, about {gap.missed} missed at the median period '
            f'{gap.period:.4f} s' + ('; the odometry held its velocity across it and its pose '
                                     'covariance grew' if event.odometry else ''))


def _singular(health, event):
    health.last_singular_shape = event.value


def _reason(event):
    return event.value


def _dropped(event):
    return f'joint_states dropped: {event.value}'


EVENTS = {
    GAP: Rule('gap', _gap_text, count=lambda health, event: health.gap(event.value,
                                                                       event.odometry)),
    TIME_JUMP: Rule(  # throttled too: inputs stamped by two clocks that disagree jump each time
        'time_jump', lambda event: f'time jumped back by {event.value:.3f} s: inputs and '
                                   'odometry reset'),
    ODOMETRY_SKIPPED: Rule('odometry', lambda event: f'odometry: {event.value}'),
    IGNORED: Rule(IGNORED, _reason),
    DROPPED: Rule(lambda event: f'joint_states/{event.problem}', _dropped),
    NON_FINITE: Rule(NON_FINITE, _dropped),
    STALE: Rule(STALE, lambda event: f'{event.value}: not publishing (set twist.assume_zero '
                                     'to use zero)'),
    STALE_JOINTS: Rule(STALE_JOINTS, lambda event: f'{event.value}: not publishing (set '
                                                   'joint_states.hold_stale to hold their last '
                                                   'values)'),
    # A stream without velocities starts so: said, not warned.
    WAITING: Rule(WAITING, _reason, info=lambda event: event.value.endswith(RATES_PENDING)),
    OUTSIDE_GRID: Rule(OUTSIDE_GRID, _reason),
    UNDEFINED_FRAME: Rule(UNDEFINED_FRAME, _reason),
    SINGULAR: Rule(SINGULAR, _reason, count=_singular),
}


def throttle_kind(rule, event):
    """Return the kind of warning an event is throttled under."""
    return rule.throttle if isinstance(rule.throttle, str) else rule.throttle(event)


def not_published(update):
    """Return None for a published update, else its kind for the diagnostics' counts."""
    if update.outcome == PUBLISHED:
        return None
    if update.outcome == IGNORED:   # another driver's joints are not a drop
        return NOT_THIS_CHAIN
    if update.outcome == DROPPED:
        return f'joint_states/{update.kind}'
    return update.outcome


class Throttle:
    """
    The node's warnings, at most one of each kind per period, and its events' lines.

    :param logger: the node's logger
    :param clock: a function returning seconds on a steady clock
    """

    def __init__(self, logger, clock, period):
        self._logger = logger
        self._clock = clock
        self._period = period
        self._last = {}

    def may_warn(self, kind):
        """Return True (and count it) when a warning of this kind is not throttled now."""
        now = self._clock()
        if now - self._last.get(kind, -math.inf) >= self._period:
            self._last[kind] = now
            return True
        return False

    def warn(self, kind, text):
        """Log a warning unless one of its kind went out within the period."""
        if self.may_warn(kind):
            self._logger.warning(text)

    def event(self, event, health):
        """Count an update's event and log its line, throttled (:data:`EVENTS`)."""
        rule = EVENTS.get(event.kind)
        if rule is None:
            return
        if rule.count is not None:
            rule.count(health, event)
        if not self.may_warn(throttle_kind(rule, event)):   # throttled: not even formatted
            return
        if rule.info is not None and rule.info(event):
            self._logger.info(rule.text(event))
        else:
            self._logger.warning(rule.text(event))


def log(logger, level, text):
    """Log a line of the configuration manager at its level."""
    # One call per level: rclpy's logger refuses a second severity from one line.
    if level == INFO:
        logger.info(text)
    elif level == WARNING:
        logger.warning(text)
    else:
        logger.error(text)


def clock_jump_text(jump):
    """Return the warning of a clock jump (rclpy's TimeJump): back, or another source."""
    if jump.clock_change.name in ('ROS_TIME_ACTIVATED', 'ROS_TIME_DEACTIVATED'):
        return f'clock changed ({jump.clock_change.name}): inputs and odometry reset'
    return (f'time jumped back by {-jump.delta.nanoseconds * 1e-9:.3f} s (clock): inputs and '
            'odometry reset')

"""
The node's table of what it says about an update's events (planar_kinematics.ros.events).

Without a graph: each event kind an update can carry has one rule, its line is
the one the node has always logged, and events of one kind are throttled
together (a drop per kind of problem).  The events themselves are held to
their input streams in test/pipeline/runtime/test_update_events.py; the lines reaching
/rosout through a running node in test_node_raw_payloads.py and test_time.py.
"""

from planar_kinematics.pipeline.runtime import update as pl
from planar_kinematics.pipeline.runtime.health import Health, NOT_THIS_CHAIN
from planar_kinematics.pipeline.runtime.inputs import Gap
from planar_kinematics.ros.events import EVENTS, not_published, Throttle, throttle_kind
import pytest

OUTCOMES = [pl.DROPPED, pl.WAITING, pl.STALE, pl.NON_FINITE, pl.STALE_JOINTS, pl.OUTSIDE_GRID,
            pl.SINGULAR, pl.UNDEFINED_FRAME, pl.IGNORED]


def said(event):
    """Return (throttle kind, level, line) of an event as the node logs it."""
    rule = EVENTS[event.kind]
    info = rule.info is not None and rule.info(event)
    return throttle_kind(rule, event), 'info' if info else 'warning', rule.text(event)


@pytest.mark.parametrize('outcome', OUTCOMES)
def test_every_outcome_not_published_has_one_rule(outcome):
    assert outcome in EVENTS


def test_a_gap_s_line_and_its_count():
    event = pl.Event(pl.GAP, Gap(1.0, 1.5, 49, 0.01), odometry=True)
    assert said(event) == ('gap', 'warning', (
        'joint_states gap: 0.500 s between stamps 1.000 s and 1.500 s, about 49 missed at the '
        'median period 0.0100 s; the odometry held its velocity across it and its pose '
        'covariance grew'))
    assert said(event._replace(odometry=False))[2].endswith('median period 0.0100 s')
    health = Health(0.0)
    EVENTS[pl.GAP].count(health, event)
    assert (health.gaps, health.missed, health.odometry_gaps) == (1, 49, 1)


def test_lines_of_the_other_events():
    assert said(pl.Event(pl.TIME_JUMP, 2.5)) == (
        'time_jump', 'warning', 'time jumped back by 2.500 s: inputs and odometry reset')
    assert said(pl.Event(pl.ODOMETRY_SKIPPED, 'stamp repeats')) == (
        'odometry', 'warning', 'odometry: stamp repeats')
    assert said(pl.Event(pl.DROPPED, 'joint_states at 1 s: bad', problem='position')) == (
        'joint_states/position', 'warning', 'joint_states dropped: joint_states at 1 s: bad')
    assert said(pl.Event(pl.STALE, 'no body_twist within twist.timeout = 0.5 s'))[2] == (
        'no body_twist within twist.timeout = 0.5 s: not publishing (set twist.assume_zero to '
        'use zero)')
    assert said(pl.Event(pl.STALE_JOINTS, 'stale joint_states of a'))[2] == (
        'stale joint_states of a: not publishing (set joint_states.hold_stale to hold their '
        'last values)')


def test_a_start_without_velocities_is_said_not_warned():
    waiting = 'waiting for joint_states of [a]'
    assert said(pl.Event(pl.WAITING, waiting)) == (pl.WAITING, 'warning', waiting)
    rates = f'{waiting}: they have positions but no velocities; {pl.RATES_PENDING}'
    assert said(pl.Event(pl.WAITING, rates)) == (pl.WAITING, 'info', rates)


def test_a_singular_shape_is_kept_for_the_diagnostics():
    health = Health(0.0)
    EVENTS[pl.SINGULAR].count(health, pl.Event(pl.SINGULAR, 'the wheels do not fix xi'))
    assert health.last_singular_shape == 'the wheels do not fix xi'


def _update(outcome, reason, kind=None):
    return pl.Update(outcome=outcome, reason=reason, kind=kind)


def test_the_diagnostics_kind_of_an_update():
    assert not_published(_update(pl.PUBLISHED, None)) is None
    assert not_published(_update(pl.IGNORED, 'names no chain joint')) == NOT_THIS_CHAIN
    assert not_published(_update(pl.DROPPED, 'x', 'stamp')) == 'joint_states/stamp'
    assert not_published(_update(pl.STALE, 'x')) == pl.STALE


class Logger:
    """Collects (level, line) as rclpy's logger would log them."""

    def __init__(self):
        self.lines = []

    def info(self, text):
        self.lines.append(('info', text))

    def warning(self, text):
        self.lines.append(('warning', text))


def test_the_throttle_lets_one_warning_of_a_kind_through_per_period():
    now = [0.0]
    logger = Logger()
    throttle = Throttle(logger, lambda: now[0], 2.0)
    throttle.warn('a', 'first')
    throttle.warn('a', 'again')   # within the period: not logged
    throttle.warn('b', 'other kind')
    now[0] = 2.0
    throttle.warn('a', 'after the period')
    assert logger.lines == [('warning', 'first'), ('warning', 'other kind'),
                            ('warning', 'after the period')]


def test_the_throttle_counts_an_event_even_when_its_line_is_throttled():
    logger = Logger()
    throttle = Throttle(logger, lambda: 0.0, 2.0)
    health = Health(0.0)
    event = pl.Event(pl.GAP, Gap(1.0, 1.5, 49, 0.01), odometry=False)
    throttle.event(event, health)
    throttle.event(event, health)
    assert [level for level, _ in logger.lines] == ['warning']
    assert logger.lines[0][1] == said(event)[2]
    assert health.gaps == 2

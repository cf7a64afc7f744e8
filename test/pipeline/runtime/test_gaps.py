"""
Gaps in the joint_states stream: detection, the odometry's grown covariance, /diagnostics.

Streams are made up with known missing messages, so the expected gap counts,
missed counts and lengths are those written into them.  The grown pose
variance is checked against the rule of planar_kinematics.pipeline.runtime.update's
docstring, from the body velocities xi = -A(r) r_dot at the gap's two ends.
"""

import math

import numpy as np
from planar_kinematics.locomotion.gait import serpenoid
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.pipeline.runtime.health import Health, OK, WARN
from planar_kinematics.pipeline.runtime.inputs import (GapDetector, lossless_inputs, MIN_INTERVALS,
                                                       subscribed_inputs)
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from support.tools import CONFIG

RATE = 50.0


def jittered(n, rate=RATE, jitter=0.2, seed=1):
    """Return n stamps at rate Hz, each off its tick by up to +-jitter periods."""
    rng = np.random.default_rng(seed)
    return (10.0 + (np.arange(n) + rng.uniform(-jitter, jitter, n)) / rate).tolist()


def test_jitter_is_no_gap_and_missing_messages_are_counted():
    stamps = jittered(200)
    detector = GapDetector()
    assert [detector.take(t, ['a']) for t in stamps] == [None] * 200
    detector = GapDetector()
    missing = set(range(50, 54)) | {120}
    gaps = [g for k, t in enumerate(stamps) if k not in missing
            for g in [detector.take(t, ['a'])] if g is not None]
    assert [(g.start, g.end, g.missed) for g in gaps] == [
        (stamps[49], stamps[54], 4), (stamps[119], stamps[121], 1)]
    assert math.isclose(gaps[0].period, 1.0 / RATE, rel_tol=0.05)
    assert (detector.gaps, detector.missed) == (2, 5)
    assert detector.longest == stamps[54] - stamps[49]


def test_no_judgement_before_the_period_is_known_and_none_across_a_restart():
    # The first MIN_INTERVALS intervals only teach the period, however long: each is
    # longer than GAP_FACTOR times the median of those before it, so a judged one is a gap.
    detector = GapDetector()
    stamps = [10.0 + 0.1 * k ** 2 for k in range(MIN_INTERVALS + 1)]
    assert [detector.take(t) for t in stamps] == [None] * (MIN_INTERVALS + 1)
    assert detector.gaps == 0
    # One past the boundary: the interval after the first MIN_INTERVALS is judged.
    detector = GapDetector()
    stamps = [10.0 + k / RATE for k in range(MIN_INTERVALS + 1)]
    assert [detector.take(t) for t in stamps] == [None] * (MIN_INTERVALS + 1)
    gap = detector.take(stamps[-1] + 3.0 / RATE)
    assert gap is not None, f'no gap at interval {MIN_INTERVALS + 1}, the first judged'
    assert (gap.start, gap.missed) == (stamps[-1], 2) and detector.gaps == 1
    detector = GapDetector()
    for k in range(20):
        detector.take(10.0 + k / RATE)
    detector.restart()   # time went back
    assert detector.take(5.0) is None and detector.take(5.0 + 1.0 / RATE) is None
    assert detector.take(5.0 + 4.0 / RATE).missed == 2


def test_two_publishers_of_one_chain_are_judged_apart():
    a, b = jittered(100, seed=2), [t + 0.007 for t in jittered(100, seed=3)]
    detector = GapDetector()
    events = sorted([(t, ('a1', 'a2')) for t in a]
                    + [(t, ('b1',)) for k, t in enumerate(b) if k != 60])
    gaps = [g for t, names in events for g in [detector.take(t, names)] if g is not None]
    assert [(g.start, g.end, g.missed) for g in gaps] == [(b[59], b[61], 1)]


def test_lossless_and_subscribed_inputs():
    assert lossless_inputs(True, 'topic') == {'joint_states', 'body_twist'}
    assert lossless_inputs(False, 'connection') == {'joint_states'}
    assert lossless_inputs(False, 'topic') == set()
    swimmer = config_from_file(CONFIG / 'swimmer_viscous.yaml')
    assert subscribed_inputs(swimmer) == ('joint_states',)
    assert subscribed_inputs(config_from_file(CONFIG / 'three_link_swimmer.yaml')) == (
        'joint_states', 'body_twist')


def _drive(pipeline, gait, missing=(), cycles=1, rate=RATE, start=10.0):
    """Feed one sampled gait, leaving out the indices in missing; return the updates."""
    names = list(pipeline.config.chain.joint_names)
    updates = {}
    for k in range(int(round(cycles * rate / gait.frequency)) + 1):
        if k in missing:
            continue
        r, r_dot = gait.joints(np.array([k / rate]))
        updates[k] = pipeline.joint_state(start + k / rate, names, r[0].tolist(),
                                          r_dot[0].tolist())
        assert updates[k].outcome == PUBLISHED
    return updates


def test_odometry_pose_covariance_grows_over_a_gap_and_resets_with_the_odometry():
    config = config_from_file(CONFIG / 'swimmer_viscous.yaml')
    gait = serpenoid(config.chain.joint_names, frequency=1.0)
    model = swim(config, gait).displacements[0]
    whole = Pipeline(config)
    _drive(whole, gait)
    # Every message: within 1 % of the model, nothing flagged.
    assert abs(whole.world.odometry.pose[0] - model[0]) < 0.01 * abs(model[0])
    assert whole.pose_covariance_diagonal == (0.0,) * 6 and whole.gaps.gaps == 0
    holed = Pipeline(config)
    missing = range(10, 14)
    updates = _drive(holed, gait, missing)
    assert holed.gaps.gaps == 1 and holed.gaps.missed == 4
    # The rule: sigma grows by the larger speed (turn rate) at both ends x the missed time.
    ends = np.abs([updates[9].world.xi_beta, updates[14].world.xi_beta])
    missed_time = 4.0 / RATE
    sigma_xy = np.hypot(ends[:, 0], ends[:, 1]).max() * missed_time
    sigma_yaw = ends[:, 2].max() * missed_time
    diagonal = holed.pose_covariance_diagonal
    np.testing.assert_allclose(diagonal, [sigma_xy ** 2, sigma_xy ** 2, 0, 0, 0, sigma_yaw ** 2],
                               rtol=1e-9, atol=0)
    # The odometry is off by more than 1 % here, and within the grown sigma.
    error = holed.world.odometry.pose - whole.world.odometry.pose
    assert abs(error[0]) > 0.01 * abs(model[0])
    assert abs(error[0]) < math.sqrt(diagonal[0]) and abs(error[2]) < math.sqrt(diagonal[5])
    # A reset starts the covariance afresh from odometry.pose_covariance_diagonal.
    holed.world.odometry.reset()
    _drive(holed, gait, start=20.0, cycles=0.1)
    assert holed.pose_covariance_diagonal == config.odometry.pose_covariance_diagonal


def test_health_warns_for_a_gap_in_its_window_and_keeps_the_counts():
    health = Health(0.0, mobile=False)
    for k in range(50):
        health.joint_state(k / RATE)
        health.published_message(k / RATE, k / RATE)
    detector = GapDetector()
    gaps = [g for k in range(50) if k not in (20, 21, 22)
            for g in [detector.take(10.0 + k / RATE)] if g is not None]
    health.gap(gaps[0], odometry=True)
    report = health.report(0.99)
    assert report.level == WARN
    assert report.message.startswith('joint_states gap: 1 in the last 1.0 s, about 3 missed; '
                                     'the last 0.080 s after 10.380 s')
    assert report.message.endswith('the odometry crossed it (pose covariance grown)')
    values = dict(report.values)
    assert values['joint_states gaps'] == '1' and values['joint_states missed in gaps'] == '3'
    assert values['joint_states longest gap (s)'] == '0.080'
    assert values['odometry crossed gaps'] == '1'
    assert values['stale inputs'] == 'none' and values['body_twist rate (Hz)'] == 'not used'
    for k in range(50, 100):
        health.joint_state(k / RATE)
        health.published_message(k / RATE, k / RATE)
    report = health.report(1.99)
    assert (report.level, report.message) == (OK, 'publishing')
    assert dict(report.values)['joint_states gaps'] == '1'

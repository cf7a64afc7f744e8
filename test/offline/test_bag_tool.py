"""
planar_kinematics_bag: input bags written here with rosbags, outputs checked against the core.

The tool runs the node's per-message pipeline; its outputs are checked, to
1e-12 relative, against routes that do not go through the tool: the core's
batch path ``body_velocities`` on the inputs the test wrote, the notes' closed
form for the RP arm, finite differences of forward kinematics multiplied out
link by link (test/support/reference_kinematics.py), and the node's
:class:`Pipeline` fed message by message by the test.  The tool runs as a
subprocess, the way users run it.
"""

import os
from pathlib import Path

import numpy as np
from planar_kinematics.offline import bag_tool
from planar_kinematics.offline.bags import output_topics, reading, replay, replay_chunks, split_ns
from planar_kinematics.offline.bags import twist_stamped as build_twist
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest
from rosbags.rosbag2 import Reader
from support import reference_kinematics as ref
from support.model import Model, read_params_file, write_params
from support.tools import (assert_clean_error, CONFIG, demo_like_bag, input_records, JOINT_STATE,
                           joint_state, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           TWIST_STAMPED, twist_stamped, TYPESTORE, write_bag, xi_of)

SWIMMER = CONFIG / 'three_link_swimmer.yaml'
RP_ARM = CONFIG / 'rp_arm.yaml'
TOOL = 'planar_kinematics_bag'


RTOL = 1e-12


def assert_twists_close(actual, expected, rtol=RTOL, atol=0.0, err_msg=''):
    """
    Assert twists agree to ``rtol`` relative to each expected twist's largest component.

    A component near zero is held to the twist's scale, not its own (cancellation
    leaves ~1e-17 there); ``atol`` adds an absolute allowance (estimated rates).
    """
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, (actual.shape, expected.shape, err_msg)
    scale = np.max(np.abs(expected), axis=-1, keepdims=True)
    error = np.abs(actual - expected)
    assert np.all(error <= rtol * scale + atol), (
        f'{err_msg}: relative error {np.max(error / np.maximum(scale, 1e-300)):.3g}\n'
        f'actual {actual}\nexpected {expected}')


def check_outputs(model, output_bag, times, r, r_dot, xi, indices=None, atol=0.0):
    """
    Assert the output bag holds, for each sample in ``indices``, the core's twists.

    The core's batch path (``body_velocities``) is the expected value: another
    route than the per-message update the tool runs, held to 1e-12 relative.

    :return: topic -> list of records, for further checks
    """
    out = read_bag(output_bag)
    topics = model.topic_table()
    assert set(out) == set(topics), sorted(out)
    indices = range(len(times)) if indices is None else list(indices)
    for topic, (frame_id, _, _) in topics.items():
        records = out[topic]
        assert len(records) == len(indices), (topic, len(records))
        for (timestamp, msgtype, msg), k in zip(records, indices):
            assert msgtype == TWIST_STAMPED
            assert msg.header.frame_id == frame_id
            assert stamp_of(msg) == split(times[k]), topic
            # The bag time is the joint state's, written 1 us after its stamp.
            assert timestamp == int(round((times[k] + 1e-6) * 1e9))
            expected = model.expected(r[k], r_dot[k], None if xi is None else xi[k])[topic]
            assert_twists_close(xi_of(msg), expected, atol=atol, err_msg=f'{topic} sample {k}')
            assert (msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y) == (0, 0, 0)
    return out


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_mobile_chain_matches_the_core(tmp_path, storage):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 60)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi), storage)
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out',
                      '--storage', storage)
    assert result.returncode == 0, result.stderr
    assert '60 joint states, 60 body twists -> 60 updates, 600 twists on 10 topics' in \
        result.stdout
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi)
    assert 'replaying' not in result.stderr   # no progress bar off a terminal


def test_fixed_rp_arm_matches_the_notes_closed_form(tmp_path):
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 40, seed=4)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    out = check_outputs(model, tmp_path / 'out', times, r, r_dot, None)
    # The notes: xi_h2 = (delta_dot, (l1 + delta + l2) alpha_dot, alpha_dot), l1 = 1, l2 = 0.5.
    for topic in ('/link_twists/link2_distal', '/body_frame/twist'):
        for (_, _, msg), (alpha, delta), (alpha_dot, delta_dot) in zip(out[topic], r, r_dot):
            assert_twists_close(
                xi_of(msg), [delta_dot, (1.0 + delta + 0.5) * alpha_dot, alpha_dot])


def finite_difference(params, tmp_path):
    """Return a copy of a params file with joint_states.velocity_estimator finite_difference."""
    return params_file(tmp_path, params,
                       **{'joint_states.velocity_estimator': 'finite_difference'})


def test_rates_are_estimated_without_velocities(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, _, xi = smooth_inputs(2, 30, seed=2)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, None, xi))
    result = run_tool(TOOL, '--params', finite_difference(SWIMMER, tmp_path), source,
                      tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    assert '-> 29 updates' in result.stdout
    assert 'skipped 1 joint state(s): waiting for joint_states of' in result.stdout
    # Backward differences of consecutive stamped positions; none for the first sample.
    r_dot = np.zeros_like(r)
    r_dot[1:] = np.diff(r, axis=0) / np.diff(times)[:, None]
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi, indices=range(1, 30),
                  atol=1e-9)


def test_stale_twist_skips_joint_states_like_the_node(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 60, seed=3)
    twist_until = times[9]
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi,
                                                      twist_until=twist_until))
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    # The last twist (sample 9) stays fresh for twist.timeout = 0.5 s.
    fresh = [k for k, t in enumerate(times) if t - twist_until <= model.timeout + 1e-9]
    assert len(fresh) == 10 + 25
    xi_used = np.array([xi[min(k, 9)] for k in range(len(times))])
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi_used, indices=fresh)
    assert 'no body_twist within twist.timeout = 0.5 s' in result.stdout


def test_non_finite_result_drops_the_joint_state_whole(tmp_path):
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 12, seed=6)
    bad = r_dot.copy()
    bad[5] = [1e308, 1e308]   # finite input, but l * alpha_dot would overflow to inf
    source = write_bag(tmp_path / 'in', input_records(model, times, r, bad))
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    assert ('skipped 1 joint state(s): non-finite or huge (beyond +-1e+100) velocity of '
            "['alpha', 'delta']") in result.stdout
    assert 'Warning' not in result.stderr, result.stderr
    check_outputs(model, tmp_path / 'out', times, r, r_dot, None,
                  indices=[k for k in range(12) if k != 5])


def test_topic_names_with_or_without_leading_slash(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 10, seed=5)
    records = input_records(model, times, r, r_dot, xi, joint_topic='/robot/js',
                            twist_topic='/robot/twist')
    # A decoy on the default names that must not be read.
    records.append(('/joint_states', JOINT_STATE, times[0],
                    joint_state(times[0], model.joint_names, [9.0, 9.0], [9.0, 9.0])))
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', SWIMMER, '--joint-states', 'robot/js',
                      '--body-twist', '/robot/twist', source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi)


def test_progress_bar_on_request(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 20)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi))
    result = run_tool(TOOL, '--params', SWIMMER, '--progress', source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    # tqdm's bar, named after the input bag.
    assert 'in: 100%' in result.stderr and '40/40' in result.stderr


# -- errors ------------------------------------------------------------------------------

@pytest.fixture
def swimmer_bag(tmp_path):
    """Return a small valid input bag of the swimmer."""
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 5)
    return write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi))


def test_missing_bag(tmp_path):
    result = run_tool(TOOL, '--params', SWIMMER, tmp_path / 'nope', tmp_path / 'out')
    assert_clean_error(result, 'planar_kinematics_bag: error:', 'nope', 'no such bag')
    assert not (tmp_path / 'out').exists()


def test_not_a_bag(tmp_path):
    (tmp_path / 'empty').mkdir()
    result = run_tool(TOOL, '--params', SWIMMER, tmp_path / 'empty', tmp_path / 'out')
    assert_clean_error(result, 'not a readable rosbag2')


def test_bag_without_joint_states(tmp_path):
    times = [1.0, 1.02]
    source = write_bag(tmp_path / 'in', [('/body_twist', TWIST_STAMPED, t,
                                          twist_stamped(t, (0.1, 0.0, 0.0))) for t in times])
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert_clean_error(result, 'no topic /joint_states', '--joint-states',
                       'topics in the bag: /body_twist')
    assert not (tmp_path / 'out').exists()


def test_mobile_chain_without_body_twist(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, _ = smooth_inputs(2, 5)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, None))
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert_clean_error(result, 'no topic /body_twist', 'mobile chain needs the body twist')


def test_wrong_message_type(tmp_path):
    source = write_bag(tmp_path / 'in', [('/joint_states', TWIST_STAMPED, 1.0,
                                          twist_stamped(1.0, (0.1, 0.0, 0.0)))])
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert_clean_error(result, 'topic /joint_states has type geometry_msgs/msg/TwistStamped',
                       'expected sensor_msgs/msg/JointState')


@pytest.mark.parametrize('names', [['q1', 'q2'], ['alpha', 'q2']], ids=['none', 'one'])
def test_params_file_that_does_not_match_the_bag(tmp_path, names):
    times = [1.0, 1.02]
    source = write_bag(tmp_path / 'in', [
        ('/joint_states', JOINT_STATE, t, joint_state(t, names, [0.1, 0.2], [0.0, 0.0]))
        for t in times])
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    line = assert_clean_error(result, 'the params file does not match the bag',
                              "the chain's joints: ['alpha', 'delta']",
                              f"the bag's: {sorted(names)}")
    assert 'no twists computed' not in line
    assert not (tmp_path / 'out').exists()


def test_wrong_params_file_names_the_joints_before_the_body_twist(tmp_path):
    # snake_10.yaml (a mobile chain wanting /body_twist) on the demo's swimmer bag:
    # the decisive problem is the joints, and both tools say that first, alike.
    source, *_ = demo_like_bag(tmp_path / 'bag')
    snake = CONFIG / 'snake_10.yaml'
    result = run_tool(TOOL, '--params', snake, source, tmp_path / 'out')
    line = assert_clean_error(result, 'the params file does not match the bag',
                              "the bag's: ['alpha1', 'alpha2']")
    assert 'body-twist' not in line and 'body_twist' not in line, line
    assert not (tmp_path / 'out').exists()
    plot = run_tool('planar_kinematics_plot', '--params', snake, '--bag', source,
                    '--output', tmp_path / 'x.png')
    plot_line = assert_clean_error(plot, 'the params file does not match the bag')
    assert line.split(': error: ', 1)[1] == plot_line.split(': error: ', 1)[1]


def test_matching_joints_then_the_missing_body_twist(tmp_path):
    # The joints match, so the missing body twist is the problem named.
    source, *_ = demo_like_bag(tmp_path / 'bag')
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert_clean_error(result, 'no topic /body_twist', 'set --body-twist')


def test_bad_params(tmp_path, swimmer_bag):
    params = params_file(tmp_path, SWIMMER, **{'chain.link_lengths': [1.0, -0.5, 1.0]})
    result = run_tool(TOOL, '--params', params, swimmer_bag, tmp_path / 'out')
    assert_clean_error(result, 'chain.link_lengths[1] = -0.5', 'must be positive')
    result = run_tool(TOOL, '--params', tmp_path / 'missing.yaml', swimmer_bag, tmp_path / 'out')
    assert_clean_error(result, 'missing.yaml', 'cannot read params file')
    assert not (tmp_path / 'out').exists()


def test_existing_output_is_left_alone(tmp_path, swimmer_bag):
    existing = tmp_path / 'out'
    existing.mkdir()
    (existing / 'keep.txt').write_text('mine', encoding='utf-8')
    result = run_tool(TOOL, '--params', SWIMMER, swimmer_bag, existing)
    assert_clean_error(result, 'exists already')
    assert (existing / 'keep.txt').read_text(encoding='utf-8') == 'mine'


def test_usage_error_without_params(tmp_path, swimmer_bag):
    result = run_tool(TOOL, swimmer_bag, tmp_path / 'out')
    assert result.returncode == 2 and '--params' in result.stderr
    assert 'Traceback' not in result.stderr


# -- the tool answers a stream as the node's pipeline does ---------------------------------

def params_file(tmp_path, base, **overrides):
    """Write a copy of the params file ``base`` with dotted-name overrides; return its path."""
    path = tmp_path / f'{base.stem}_{len(list(tmp_path.iterdir()))}.yaml'
    write_params(path, dict(read_params_file(base), **overrides))
    return path


def hard_stream(model, count, seed):
    """
    Return bag records of a swimmer stream with every kind of message a chunk can hold.

    Good joint states and twists (50 Hz), with: twists that stop (stale) and resume,
    joint states with a wrong length, a NaN position, duplicate names, a rate
    beyond the input bound (dropped at the door), partial joint states, zero
    stamps (bag time used), joint states without velocities, a stretch naming
    one joint only (the other goes stale) and a time jump back (the stamps
    restart 10 s earlier at sample 250; the bag times run on).
    """
    rng = np.random.default_rng(seed)
    times, r, r_dot, xi = smooth_inputs(model.chain.n, count, seed=seed)
    names = list(model.joint_names)
    records = []
    for k, t in enumerate(times):
        kind = rng.integers(0, 12)
        if 300 <= k < 340:
            kind = 6                                      # joint 2 goes stale
        t_stamp = t - 10.0 if k >= 250 else t
        if not 10 <= k % 60 < 50 and kind != 0:   # twists stop for 0.8 s of each 1.2 s: stale
            stamp = 0.0 if kind == 1 else t_stamp
            msg = twist_stamped(stamp, xi[k])
            records.append(('/body_twist', TWIST_STAMPED, t, msg))
        position, velocity, joint_names = list(r[k]), list(r_dot[k]), list(names)
        if kind == 2:
            velocity = velocity[:-1]                      # dropped: wrong length
        elif kind == 3:
            position[0] = float('nan')                    # dropped: NaN
        elif kind == 4:
            joint_names[-1] = joint_names[0]              # dropped: duplicate names
        elif kind == 5:
            velocity[0] = 1e300                           # dropped: beyond the input bound
        elif kind == 6:
            joint_names, position, velocity = joint_names[:1], position[:1], velocity[:1]
        elif kind == 7:
            velocity = []                                 # rates estimated
        stamp = 0.0 if kind == 8 else t_stamp
        records.append(('/joint_states', JOINT_STATE, t + 1e-6,
                        joint_state(stamp, joint_names, position, velocity)))
    return records


def per_message(config, source):
    """
    Return [(bag time, (sec, nanosec), links, beta)] of the node's Pipeline, fed by the test.

    Written from the node's callbacks, not from the tool: every message of
    /joint_states and /body_twist in bag order, its time the header stamp or,
    when zero, the bag time.
    """
    pipeline, out = Pipeline(config), []
    with Reader(source) as reader:
        inputs = [c for c in reader.connections if c.topic in ('/joint_states', '/body_twist')]
        for connection, timestamp, data in reader.messages(connections=inputs):
            msg = TYPESTORE.deserialize_cdr(data, connection.msgtype)
            stamp = msg.header.stamp
            zero = not (stamp.sec or stamp.nanosec)
            t = timestamp * 1e-9 if zero else stamp.sec + 1e-9 * stamp.nanosec
            if connection.topic == '/body_twist':
                pipeline.body_twist(t, (msg.twist.linear.x, msg.twist.linear.y,
                                        msg.twist.angular.z))
                continue
            update = pipeline.joint_state(t, list(msg.name), msg.position, msg.velocity)
            if update.outcome == PUBLISHED:
                out.append((timestamp, split_ns(timestamp) if zero else (stamp.sec,
                                                                         stamp.nanosec),
                            update.links, update.beta))
    return out


def test_a_stamp_of_zero_seconds_and_some_nanoseconds_is_the_message_time(tmp_path):
    # Only (0 s, 0 ns) takes the bag time: a stream stamped from t = 0 (a simulator) has
    # (0 s, n ns) for its first second, as the node reads it too.
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 10, start=0.02)   # 0.02 s .. 0.2 s
    records = [(topic, kind, t + 100.0, msg)   # bag times 100 s later
               for topic, kind, t, msg in input_records(model, times, r, r_dot)]
    assert {stamp_of(msg)[0] for *_, msg in records} == {0}
    observed = []
    with reading(write_bag(tmp_path / 'in', records)) as reader:
        chunks = list(replay_chunks(reader, config_from_file(RP_ARM),
                                    observe=lambda bag_time, t, *_: observed.append(t)))
    np.testing.assert_allclose(observed, times, rtol=0, atol=1e-9,
                               err_msg='the time of a (0 s, n ns) stamp is not its stamp')
    assert [(part.sec[m], part.nanosec[m]) for part in chunks
            for m in range(len(part.timestamps))] == [split(t) for t in times]


@pytest.mark.parametrize('chunk', [1, 7, 1024])
@pytest.mark.parametrize('overrides', [
    {}, {'body_frame.type': 'link', 'body_frame.link': 'link1', 'body_frame.point': 'distal',
         'publish.frames': ['proximal', 'medial', 'distal']},
    {'body_frame.type': 'centered', 'twist.input_frame': 'body',
     'body_frame.offset': [0.1, -0.2, 0.3]},
    {'odometry.enabled': True, 'publish.representation': 'world_aligned'}],
    ids=['com_mean', 'link', 'centered_body', 'odometry_world_aligned'])
def test_replay_equals_the_per_message_pipeline(tmp_path, chunk, overrides):
    params = params_file(tmp_path, SWIMMER, **overrides)
    config = config_from_file(params)
    model = Model.from_file(SWIMMER)
    source = write_bag(tmp_path / 'in', hard_stream(model, 400, seed=chunk))
    expected = per_message(config, source)
    counts = {}
    with reading(source) as reader:
        got = list(replay(reader, config, counts=counts))
        reader_chunks = list(replay_chunks(reader, config, chunk=chunk))
    assert max(len(part.timestamps) for part in reader_chunks) <= chunk
    assert 100 < len(expected) < 400   # the stream published some and skipped some
    outcomes = counts['outcomes']
    assert outcomes.get('stale', 0) > 0 and outcomes.get('dropped', 0) > 0
    assert outcomes.get('stale_joints', 0) > 0, outcomes
    assert sum(outcomes.values()) == counts['joint_states']
    assert outcomes['published'] == len(expected)
    rows = [(part, m) for part in reader_chunks for m in range(len(part.timestamps))]
    assert len(got) == len(rows) == len(expected)
    for (timestamp, stamp, links, beta), (part, m), e in zip(got, rows, expected):
        assert (timestamp, stamp) == (e[0], e[1])
        assert (timestamp, stamp) == (part.timestamps[m], (part.sec[m], part.nanosec[m]))
        assert_twists_close(beta, e[3], err_msg='beta')
        assert_twists_close(part.beta[m], e[3], err_msg='beta of the chunk')
        for k, twists in enumerate(e[2]):
            if twists is None:
                assert links[k] is None and part.links[k] is None
            else:
                assert_twists_close(links[k], twists, err_msg=f'links[{k}]')
                assert_twists_close(part.links[k][m], twists, err_msg=f'links[{k}] of the chunk')


def test_output_bag_equals_the_per_message_messages(tmp_path):
    config = config_from_file(SWIMMER)
    model = Model.from_file(SWIMMER)
    source = write_bag(tmp_path / 'in', hard_stream(model, 300, seed=11))
    expected = per_message(config, source)
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    assert f'-> {len(expected)} updates' in result.stdout
    raw = {}
    with Reader(tmp_path / 'out') as reader:
        for connection, timestamp, data in reader.messages():
            raw.setdefault(connection.topic, []).append((timestamp, bytes(data)))
    for topic in output_topics(config):
        records = raw[topic.topic]
        assert len(records) == len(expected)
        for (timestamp, data), row in zip(records, expected):
            bag_time, (sec, nanosec), links, beta = row
            assert timestamp == bag_time
            msg = TYPESTORE.deserialize_cdr(data, TWIST_STAMPED)
            assert stamp_of(msg) == (sec, nanosec) and msg.header.frame_id == topic.frame_id
            assert_twists_close(xi_of(msg), beta if topic.point is None
                                else links[topic.point][topic.link], err_msg=topic.topic)
            # The CDR template lays the bytes out as rosbags' serializer does.
            message = build_twist(sec, nanosec, topic.frame_id, xi_of(msg))
            assert data == bytes(TYPESTORE.serialize_cdr(message, TWIST_STAMPED))


def test_link_twists_equal_finite_differences_of_forward_kinematics(tmp_path):
    # Five links of unequal lengths, base link 3 of 5, mixed joints: the twists of
    # every link frame against d/dt of the frames multiplied out link by link.
    lengths = [0.4, 0.7, 1.1, 0.5, 0.9]
    types = ['revolute', 'prismatic', 'revolute', 'revolute']
    names = [f'q{k}' for k in range(4)]
    path = tmp_path / 'five.yaml'
    write_params(path, {
        'chain.link_names': [f'link{i + 1}' for i in range(5)], 'chain.link_lengths': lengths,
        'chain.joint_names': names, 'chain.joint_types': types, 'chain.base': 'mobile',
        'chain.base_link': 'link3', 'twist.input_frame': 'base',
        'publish.frames': ['proximal', 'medial', 'distal']})
    config = config_from_file(path)
    times, r, r_dot, xi = smooth_inputs(4, 12, seed=12)
    records = []
    for k, t in enumerate(times):
        records.append(('/body_twist', TWIST_STAMPED, t, twist_stamped(t, xi[k])))
        records.append(('/joint_states', JOINT_STATE, t + 1e-6,
                        joint_state(t, names, r[k], r_dot[k])))
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', path, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    out = read_bag(tmp_path / 'out')

    def frames_of(R):
        return np.stack(ref.frames(lengths, types, 'mobile', 2, None, R), axis=-4)

    for k in range(len(times)):
        F = frames_of(r[k][None])[0]                            # (3 points, 5 links, 3, 3)
        J = ref.body_fd(lambda R: frames_of(R), r[k])           # (3, 5, 3, n)
        for p, point in enumerate(('proximal', 'medial', 'distal')):
            for i in range(5):
                expected = ref.Ad_inv_of(F[p, i], xi[k]) + J[p, i] @ r_dot[k]
                frame = f'link{i + 1}' + ('' if point == 'medial' else f'_{point}')
                _, _, msg = out[f'/link_twists/{frame}'][k]
                np.testing.assert_allclose(xi_of(msg), expected, rtol=0, atol=1e-8,
                                           err_msg=f'{frame} sample {k}')
    assert len(out) == len(output_topics(config))


# -- audit: the zero-stamp fallback, twist.assume_zero, what is not written -----------------

def test_zero_stamps_take_the_bag_time(tmp_path):
    # Without velocities the rates come from the bag times; outputs carry the bag time.
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 30, seed=8)
    records = [('/joint_states', JOINT_STATE, t, joint_state(0.0, model.joint_names, r[k]))
               for k, t in enumerate(times)]
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', finite_difference(RP_ARM, tmp_path), source,
                      tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    out = read_bag(tmp_path / 'out')
    rates = np.diff(r, axis=0) / np.diff(times)[:, None]
    for topic in model.topic_table():
        assert [stamp_of(msg) for _, _, msg in out[topic]] == [split(t) for t in times[1:]]
        for (_, _, msg), k in zip(out[topic], range(1, 30)):
            np.testing.assert_allclose(xi_of(msg), model.expected(r[k], rates[k - 1])[topic],
                                       atol=1e-9)


def test_zero_stamped_twists_are_fresh_by_bag_time(tmp_path):
    # Stamped joint states at t ~ 100 s; zero-stamped twists must count at their bag time.
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 20, seed=9)
    records = []
    for k, t in enumerate(times):
        records.append(('/body_twist', TWIST_STAMPED, t, twist_stamped(0.0, xi[k])))
        records.append(('/joint_states', JOINT_STATE, t + 1e-6,
                        joint_state(t, model.joint_names, r[k], r_dot[k])))
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi)


def test_assume_zero_needs_no_twist_topic(tmp_path):
    params = params_file(tmp_path, SWIMMER, **{'twist.assume_zero': True})
    model = Model.from_file(SWIMMER)
    times, r, r_dot, _ = smooth_inputs(2, 15, seed=10)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, None))
    result = run_tool(TOOL, '--params', params, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    check_outputs(model, tmp_path / 'out', times, r, r_dot, np.zeros((15, 3)))


def test_says_which_enabled_outputs_it_does_not_write(tmp_path, swimmer_bag):
    params = params_file(tmp_path, SWIMMER, **{'odometry.enabled': True,
                                               'publish.jacobians': True})
    result = run_tool(TOOL, '--params', params, swimmer_bag, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    warning = [line for line in result.stderr.splitlines() if 'warning' in line]
    assert len(warning) == 1, result.stderr
    assert 'odometry' in warning[0] and 'Jacobians' in warning[0]
    assert 'link poses' not in warning[0] and 'markers' not in warning[0]
    result = run_tool(TOOL, '--params', SWIMMER, swimmer_bag, tmp_path / 'out2')
    assert result.returncode == 0 and 'warning' not in result.stderr


def test_warns_that_tf_is_not_written(tmp_path, swimmer_bag):
    # tf.enabled: the node would broadcast /tf; the tool writes the twists only and says so.
    params = params_file(tmp_path, SWIMMER, **{'tf.enabled': True})
    result = run_tool(TOOL, '--params', params, swimmer_bag, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    warning = [line for line in result.stderr.splitlines() if 'warning' in line]
    assert len(warning) == 1 and 'TF (tf)' in warning[0], result.stderr
    assert 'odometry' not in warning[0]
    topics = set(read_bag(tmp_path / 'out'))
    assert topics and not {'/tf', 'tf'} & topics, topics


# -- several bags --------------------------------------------------------------------------

@pytest.mark.parametrize('jobs', ['1', '2'])
def test_several_bags_into_an_output_dir(tmp_path, jobs):
    model = Model.from_file(SWIMMER)
    inputs = []
    for k, count in enumerate((12, 17)):
        times, r, r_dot, xi = smooth_inputs(2, count, seed=20 + k)
        inputs.append((write_bag(tmp_path / f'run{k}', input_records(model, times, r, r_dot,
                                                                     xi)), times, r, r_dot, xi))
    broken = tmp_path / 'broken'
    broken.mkdir()
    misspelt = params_file(tmp_path, SWIMMER, **{'twist.timout': 0.5})
    result = run_tool(TOOL, '--params', misspelt, inputs[0][0], broken, inputs[1][0],
                      '--output-dir', tmp_path / 'out', '--jobs', jobs)
    assert result.returncode == 1
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len([line for line in lines if 'timout' in line]) == 1, lines   # warned once
    errors = [line for line in lines if 'error' in line]
    assert len(errors) == 1 and 'broken' in errors[0] and 'not a readable rosbag2' in errors[0]
    for source, times, r, r_dot, xi in inputs:
        assert f'{source}: {len(times)} joint states' in result.stdout
        check_outputs(model, tmp_path / 'out' / source.name, times, r, r_dot, xi)
    assert not (tmp_path / 'out' / 'broken').exists()


def test_two_positionals_without_output_dir_only(tmp_path, swimmer_bag):
    result = run_tool(TOOL, '--params', SWIMMER, swimmer_bag, swimmer_bag, tmp_path / 'x')
    assert result.returncode == 2 and '--output-dir' in result.stderr


def test_two_demo_runs_in_one_call(tmp_path):
    # Every demo run names its bag `bag`; with demo_output/latest linking to the last,
    # `demo_output/*/bag` names three bags, two of them the same run.
    runs = tmp_path / 'demo_output'
    inputs = {name: demo_like_bag(runs / name / 'bag', seed=40 + k, count=10 + k)
              for k, name in enumerate(('run_20260101-120000', 'run_20260101-120500'))}
    (runs / 'latest').symlink_to('run_20260101-120500', target_is_directory=True)
    viscous = CONFIG / 'swimmer_viscous.yaml'
    config = config_from_file(viscous)
    argv = [runs / 'latest' / 'bag'] + [runs / name / 'bag' for name in inputs]
    result = run_tool(TOOL, '--params', viscous, *argv, '--output-dir', tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    notes = [line for line in result.stdout.splitlines() if '<parent>_<name>' in line]
    assert len(notes) == 1, result.stdout
    expected_names = {'latest_bag', 'run_20260101-120000_bag', 'run_20260101-120500_bag'}
    assert all(name in notes[0] for name in expected_names), notes[0]
    assert {path.name for path in (tmp_path / 'out').iterdir()} == expected_names
    outputs = {'run_20260101-120000': ['run_20260101-120000_bag'],
               'run_20260101-120500': ['run_20260101-120500_bag', 'latest_bag']}
    for name, (source, times, _, _) in inputs.items():
        expected = per_message(config, source)
        assert len(expected) == len(times)
        for output in outputs[name]:
            beta = read_bag(tmp_path / 'out' / output)['/body_frame/twist']
            assert len(beta) == len(expected)
            for (_, _, msg), row in zip(beta, expected):
                assert_twists_close(xi_of(msg), row[3])


def test_output_names_are_distinct_and_say_where_from():
    names = bag_tool.output_names
    assert names([Path('a/run1'), Path('b/run2.mcap')]) == ['run1', 'run2']
    assert names([Path('x/run1/bag'), Path('x/run2/bag'), Path('y/other')]) == \
        ['run1_bag', 'run2_bag', 'other']
    # Parents alike too: more of the path; a renamed output clashing with a plain name.
    assert names([Path('a/x/bag'), Path('b/x/bag')]) == ['a_x_bag', 'b_x_bag']
    assert names([Path('d/run1/bag'), Path('d/run2/bag'), Path('e/run1_bag')]) == \
        ['d_run1_bag', 'run2_bag', 'e_run1_bag']
    assert names([Path('d/run.mcap'), Path('d/run.db3')]) == ['run_mcap', 'run_db3']
    # Relative paths take their parents from the working directory.
    assert names([Path('bag'), Path('sub/bag')]) == [f'{Path.cwd().name}_bag', 'sub_bag']
    with pytest.raises(ValueError, match='given twice'):
        names([Path('r/bag'), Path(os.path.abspath('r/bag'))])


def test_the_same_bag_twice_is_a_usage_error(tmp_path, swimmer_bag):
    result = run_tool(TOOL, '--params', SWIMMER, swimmer_bag, swimmer_bag,
                      '--output-dir', tmp_path / 'out')
    assert result.returncode == 2 and 'given twice' in result.stderr, result.stderr
    assert 'Traceback' not in result.stderr and not (tmp_path / 'out').exists()

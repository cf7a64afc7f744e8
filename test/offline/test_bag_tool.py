"""
planar_kinematics_bag: input bags written here with rosbags, outputs checked against the core.

Every expected twist is the core's ``body_velocities`` evaluated in the test on
the inputs the test wrote (or, for the RP arm, the notes' closed form); the
tool runs as a subprocess, the way users run it.
"""

import math

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.offline.bags import (deserialize, output_topics, reading, replay,
                                            replay_chunks, split_ns, stamp_seconds)
from planar_kinematics.offline.bags import twist_stamped as build_twist
from planar_kinematics.offline.lockstep import Lockstep
from planar_kinematics.pipeline.parameters import config_from_file
from planar_kinematics.pipeline.update import Pipeline, PUBLISHED
import pytest
from rosbags.rosbag2 import Reader
from support.tools import (assert_clean_error, CONFIG, input_records, JOINT_STATE, joint_state,
                           Model, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           TWIST_STAMPED, twist_stamped, TYPESTORE, write_bag, xi_of)
import yaml

SWIMMER = CONFIG / 'three_link_swimmer.yaml'
RP_ARM = CONFIG / 'rp_arm.yaml'
TOOL = 'planar_kinematics_bag'


def check_outputs(model, output_bag, times, r, r_dot, xi, indices=None, atol=1e-12):
    """
    Assert the output bag holds, for each sample in ``indices``, the core's twists.

    :return: topic -> list of records, for further checks
    """
    out = read_bag(output_bag)
    topics = model.topics()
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
            np.testing.assert_allclose(xi_of(msg), expected, rtol=0, atol=atol,
                                       err_msg=f'{topic} sample {k}')
            assert (msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y) == (0, 0, 0)
    return out


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_mobile_chain_matches_the_core(tmp_path, storage):
    model = Model(SWIMMER)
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
    model = Model(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 40, seed=4)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    out = check_outputs(model, tmp_path / 'out', times, r, r_dot, None)
    # The notes: xi_h2 = (delta_dot, (l1 + delta + l2) alpha_dot, alpha_dot), l1 = 1, l2 = 0.5.
    for topic in ('/link_twists/link2_distal', '/body_frame/twist'):
        for (_, _, msg), (alpha, delta), (alpha_dot, delta_dot) in zip(out[topic], r, r_dot):
            np.testing.assert_allclose(
                xi_of(msg), [delta_dot, (1.0 + delta + 0.5) * alpha_dot, alpha_dot], atol=1e-12)


def test_rates_are_estimated_without_velocities(tmp_path):
    model = Model(SWIMMER)
    times, r, _, xi = smooth_inputs(2, 30, seed=2)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, None, xi))
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    assert '-> 29 updates' in result.stdout
    assert 'skipped 1 joint state(s): waiting for joint_states of' in result.stdout
    # Backward differences of consecutive stamped positions; none for the first sample.
    r_dot = np.zeros_like(r)
    r_dot[1:] = np.diff(r, axis=0) / np.diff(times)[:, None]
    check_outputs(model, tmp_path / 'out', times, r, r_dot, xi, indices=range(1, 30),
                  atol=1e-9)


def test_stale_twist_skips_joint_states_like_the_node(tmp_path):
    model = Model(SWIMMER)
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
    model = Model(RP_ARM)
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
    model = Model(SWIMMER)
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
    model = Model(SWIMMER)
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
    model = Model(SWIMMER)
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
    model = Model(SWIMMER)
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


def test_bad_params(tmp_path, swimmer_bag):
    with open(SWIMMER, encoding='utf-8') as stream:
        document = yaml.safe_load(stream)
    document['/**']['ros__parameters']['chain']['link_lengths'] = [1.0, -0.5, 1.0]
    params = tmp_path / 'bad.yaml'
    params.write_text(yaml.safe_dump(document), encoding='utf-8')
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


# -- the batch equals the per-message pipeline, to the bit --------------------------------

def params_file(tmp_path, base, **overrides):
    """Write a copy of the params file ``base`` with dotted-name overrides; return its path."""
    with open(base, encoding='utf-8') as stream:
        document = yaml.safe_load(stream)
    params = document['/**']['ros__parameters']
    for name, value in overrides.items():
        *groups, leaf = name.split('.')
        node = params
        for group in groups:
            node = node.setdefault(group, {})
        node[leaf] = value
    path = tmp_path / f'{base.stem}_{len(list(tmp_path.iterdir()))}.yaml'
    path.write_text(yaml.safe_dump(document), encoding='utf-8')
    return path


def hard_stream(model, count, seed):
    """
    Return bag records of a swimmer stream with every kind of message a chunk can hold.

    Good joint states and twists (50 Hz), with: twists that stop (stale) and resume,
    joint states with a wrong length, a NaN position, duplicate names, a
    non-finite result (a rate of :data:`POISON`, see :func:`poisoned`), partial
    joint states, zero stamps (bag time used), joint states without velocities,
    a stretch naming one joint only (the other goes stale) and a time jump back
    (the stamps restart 10 s earlier at sample 250; the bag times run on).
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
            velocity[0] = POISON                          # a non-finite result (poisoned)
        elif kind == 6:
            joint_names, position, velocity = joint_names[:1], position[:1], velocity[:1]
        elif kind == 7:
            velocity = []                                 # rates estimated
        stamp = 0.0 if kind == 8 else t_stamp
        records.append(('/joint_states', JOINT_STATE, t + 1e-6,
                        joint_state(stamp, joint_names, position, velocity)))
    return records


# A joint rate whose update the fixture `poisoned` makes non-finite.
POISON = 0.123456789


@pytest.fixture
def poisoned(monkeypatch):
    """
    Make the kinematics of a rate r_dot_1 = POISON non-finite, in both paths.

    Since inputs beyond 1e100 are dropped at the door, finite inputs no longer
    overflow the kinematics; this stands in for such a result, so that the
    batch's redo of a non-finite row (the node drops it and rolls back) is tested.
    """
    state_of, batch = BodyFrame.state, Lockstep.update

    def single(self, r, r_dot, *args, **kwargs):
        state = state_of(self, r, r_dot, *args, **kwargs)
        if r_dot[0] == POISON:
            state.beta = (complex(math.nan, math.nan), math.nan, math.nan, math.nan)
        return state

    def lockstep(self, r, r_dot, *args, **kwargs):
        links, beta = batch(self, r, r_dot, *args, **kwargs)
        beta[r_dot[:, 0] == POISON] = math.nan
        return links, beta

    monkeypatch.setattr(BodyFrame, 'state', single)
    monkeypatch.setattr(Lockstep, 'update', lockstep)


def per_message(config, source):
    """Return [(bag time, (sec, nanosec), links, beta)] of the node's per-message Pipeline."""
    pipeline, out = Pipeline(config), []
    with reading(source) as reader:
        for connection, timestamp, data in reader.messages():
            msg = deserialize(connection, timestamp, data)
            stamp = msg.header.stamp
            zero = not (stamp.sec or stamp.nanosec)
            t = timestamp * 1e-9 if zero else stamp_seconds(stamp)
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


def bits(values):
    return np.asarray(values, dtype=float).tobytes()


@pytest.mark.parametrize('chunk', [1, 2, 7, 64, 1024])
@pytest.mark.parametrize('overrides', [
    {}, {'body_frame.type': 'link', 'body_frame.link': 'link1', 'body_frame.point': 'distal',
         'publish.frames': ['proximal', 'medial', 'distal']},
    {'body_frame.type': 'centered', 'twist.input_frame': 'body',
     'body_frame.offset': [0.1, -0.2, 0.3]},
    {'odometry.enabled': True, 'publish.representation': 'world_aligned'}],
    ids=['com_mean', 'link', 'centered_body', 'per_message_odometry'])
def test_batch_equals_the_per_message_pipeline_bit_for_bit(tmp_path, chunk, overrides,
                                                           poisoned):
    params = params_file(tmp_path, SWIMMER, **overrides)
    config = config_from_file(params)
    model = Model(SWIMMER)
    source = write_bag(tmp_path / 'in', hard_stream(model, 400, seed=chunk))
    expected = per_message(config, source)
    counts = {}
    with reading(source) as reader:
        got = list(replay(reader, config, counts=counts))
        reader_chunks = list(replay_chunks(reader, config, chunk=chunk))
    assert max(len(part.timestamps) for part in reader_chunks) <= chunk
    assert 100 < len(expected) < 400   # the stream published some and skipped some
    assert counts['outcomes'].get('non_finite', 0) > 0
    outcomes = counts['outcomes']
    assert outcomes.get('stale', 0) > 0 and outcomes.get('dropped', 0) > 0
    assert outcomes.get('stale_joints', 0) > 0, outcomes
    rows = [(part, m) for part in reader_chunks for m in range(len(part.timestamps))]
    assert len(got) == len(rows) == len(expected)
    for (timestamp, stamp, links, beta), (part, m), e in zip(got, rows, expected):
        assert (timestamp, stamp) == (e[0], e[1])
        assert (timestamp, stamp) == (part.timestamps[m], (part.sec[m], part.nanosec[m]))
        assert bits(beta) == bits(part.beta[m]) == bits(e[3])
        for k, twists in enumerate(e[2]):
            if twists is None:
                assert links[k] is None and part.links[k] is None
            else:
                assert bits(links[k]) == bits(part.links[k][m]) == bits(twists)


def test_output_bag_bytes_equal_the_per_message_messages(tmp_path):
    config = config_from_file(SWIMMER)
    model = Model(SWIMMER)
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
            xi = beta if topic.point is None else links[topic.point][topic.link]
            assert timestamp == bag_time
            message = build_twist(sec, nanosec, topic.frame_id, xi)
            assert data == bytes(TYPESTORE.serialize_cdr(message, TWIST_STAMPED))


# -- audit: the zero-stamp fallback, twist.assume_zero, what is not written -----------------

def test_zero_stamps_take_the_bag_time(tmp_path):
    # Without velocities the rates come from the bag times; outputs carry the bag time.
    model = Model(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 30, seed=8)
    records = [('/joint_states', JOINT_STATE, t, joint_state(0.0, model.joint_names, r[k]))
               for k, t in enumerate(times)]
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    out = read_bag(tmp_path / 'out')
    rates = np.diff(r, axis=0) / np.diff(times)[:, None]
    for topic in model.topics():
        assert [stamp_of(msg) for _, _, msg in out[topic]] == [split(t) for t in times[1:]]
        for (_, _, msg), k in zip(out[topic], range(1, 30)):
            np.testing.assert_allclose(xi_of(msg), model.expected(r[k], rates[k - 1])[topic],
                                       atol=1e-9)


def test_zero_stamped_twists_are_fresh_by_bag_time(tmp_path):
    # Stamped joint states at t ~ 100 s; zero-stamped twists must count at their bag time.
    model = Model(SWIMMER)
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
    model = Model(SWIMMER)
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


# -- several bags --------------------------------------------------------------------------

@pytest.mark.parametrize('jobs', ['1', '2'])
def test_several_bags_into_an_output_dir(tmp_path, jobs):
    model = Model(SWIMMER)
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

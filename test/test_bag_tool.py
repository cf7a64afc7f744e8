"""
planar_kinematics_bag: input bags written here with rosbags, outputs checked against the core.

Every expected twist is the core's ``body_velocities`` evaluated in the test on
the inputs the test wrote (or, for the RP arm, the notes' closed form); the
tool runs as a subprocess, the way users run it.
"""

import numpy as np
import pytest
from tools_support import (assert_clean_error, CONFIG, input_records, JOINT_STATE, joint_state,
                           Model, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           TWIST_STAMPED, twist_stamped, write_bag, xi_of)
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
    assert 'replaying [' in result.stderr and '100% 40/40' in result.stderr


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


def test_joint_names_not_in_the_chain(tmp_path):
    times = [1.0, 1.02]
    source = write_bag(tmp_path / 'in', [
        ('/joint_states', JOINT_STATE, t, joint_state(t, ['q1', 'q2'], [0.1, 0.2], [0.0, 0.0]))
        for t in times])
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'out')
    assert_clean_error(result, 'no twists computed', "waiting for joint_states of ['alpha', "
                       "'delta']")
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

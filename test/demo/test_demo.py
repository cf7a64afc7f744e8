"""
The demo (``make demo``): a short run end to end, Ctrl-C, and its pure helpers.

The demo runs as a subprocess with this test run's DDS settings; its bag is
checked against the core: every twist the node published equals
``body_velocities`` of the joint state with the same stamp and the swimmer's
xi_b = -A(r) r_dot (config/swimmer_viscous.yaml: twist.source connection), and
every recorded odometry pose, relative to the first recorded one, equals the
exact zero-order-hold integration of those model velocities over the stamps
the node answered.  Nothing depends on how many messages a busy machine
delivered: the physics against the swimmer model (within 1 %) is checked on a
deterministic stream in test/pipeline/runtime/test_gaps.py.
"""

import math
import os
import re
import signal
import subprocess
import sys

import numpy as np
from planar_kinematics import demo
from planar_kinematics.core import se2
from planar_kinematics.locomotion.connection import Drag, local_connection
from planar_kinematics.locomotion.gait import serpenoid
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.pipeline.config.params_file import load_params_file
import pytest
from support.model import Model
from support.tools import (alive, children_of, CONFIG, kill_pids, png_size, read_bag, REPO,
                           ros_env, run_tool, stamp_of, wait_for, xi_of)
import yaml

pytestmark = pytest.mark.ros


def start_demo(tmp_path, *args):
    """Start ``python -m planar_kinematics.demo`` with output in files; return the Popen."""
    out = open(tmp_path / 'demo.stdout', 'w', encoding='utf-8')
    err = open(tmp_path / 'demo.stderr', 'w', encoding='utf-8')
    process = subprocess.Popen(
        [sys.executable, '-m', 'planar_kinematics.demo', '--output-dir', str(tmp_path / 'out'),
         *args], env=ros_env(), cwd=REPO, stdin=subprocess.DEVNULL, stdout=out, stderr=err)
    process.files = (out, err)
    return process


def read_output(tmp_path, process):
    """Return (stdout, stderr) of the demo so far."""
    for stream in process.files:
        stream.flush()
    return ((tmp_path / 'demo.stdout').read_text(encoding='utf-8'),
            (tmp_path / 'demo.stderr').read_text(encoding='utf-8'))


@pytest.fixture
def demo_processes():
    """Collect demo processes and their children; kill whatever is left in teardown."""
    started = {'processes': [], 'pids': []}
    try:
        yield started
    finally:
        for process in started['processes']:
            started['pids'] += children_of(process.pid)
            if process.poll() is None:
                process.kill()
                process.wait(timeout=10)
            for stream in process.files:
                stream.close()
        kill_pids(started['pids'])


def test_demo_runs_records_and_plots(tmp_path, demo_processes):
    process = start_demo(tmp_path, '--cycles', '1', '--frequency', '2')
    demo_processes['processes'].append(process)
    assert process.wait(timeout=120) == 0, read_output(tmp_path, process)
    stdout, stderr = read_output(tmp_path, process)
    assert 'Traceback' not in stderr, stderr
    assert '\x1b[' not in stdout   # not a terminal: plain lines
    assert re.search(r'^t = +[0-9.]+ s of 0\.50 s .*\| beta ', stdout, re.M), stdout
    bag = REPO / re.search(r'^  bag:  (\S+)', stdout, re.M).group(1)
    png = REPO / re.search(r'^  plot: (\S+)', stdout, re.M).group(1)
    assert bag.is_dir() and (bag / 'metadata.yaml').is_file()
    assert png.suffix == '.png' and png_size(png)[0] == 1000
    assert bag.parent.parent == tmp_path / 'out'
    assert (tmp_path / 'out' / 'latest').resolve() == bag.parent.resolve()

    model = Model.from_file(CONFIG / 'swimmer_viscous.yaml')
    recorded = read_bag(bag)
    assert set(model.topic_table()) | {'/joint_states', '/odom', '/connection', '/power'} <= set(
        recorded)
    assert '/body_twist' not in recorded   # twist.source connection: the driver sends none
    joints = {stamp_of(msg): msg for _, _, msg in recorded['/joint_states']}
    # 0.5 s at 50 Hz, both ends included, at most (a loaded machine may tick less).
    assert 2 <= len(joints) <= 26, len(joints)
    drag = Drag.from_description(model.chain, 1.0, 2.0)

    def expected_of(joint):
        xi_b = -local_connection(model.chain, drag, np.array(joint.position)) @ np.array(
            joint.velocity)
        return model.expected(joint.position, joint.velocity, xi_b)
    for topic, (frame_id, _, _) in model.topic_table().items():
        records = recorded[topic]
        assert records, topic
        for _, _, msg in records:
            joint = joints[stamp_of(msg)]
            assert list(joint.name) == model.joint_names
            assert msg.header.frame_id == frame_id
            np.testing.assert_allclose(xi_of(msg), expected_of(joint)[topic], rtol=0,
                                       atol=1e-12, err_msg=topic)
    # The odometry integrates the model's xi_beta over the stamps the node answered
    # (whatever a busy machine lost): g_{k+1} = g_k exp(xi_k (t_{k+1} - t_k)).
    odometry = sorted((stamp_of(msg), msg.pose.pose) for _, _, msg in recorded['/odom'])
    answered = sorted({stamp_of(msg) for topic in [*model.topic_table(), '/odom']
                       for _, _, msg in recorded[topic]})
    xi_beta = {stamp: expected_of(joints[stamp])['/body_frame/twist'] for stamp in answered}
    seconds = {stamp: stamp[0] + 1e-9 * stamp[1] for stamp in answered}
    g, integrated = np.zeros(3), {}
    for k, stamp in enumerate(answered):
        if k:
            before = answered[k - 1]
            g = se2.compose(g, se2.exp(xi_beta[before] * (seconds[stamp] - seconds[before])))
        integrated[stamp] = g
    first = None
    for stamp, pose in odometry:
        g_node = np.array([pose.position.x, pose.position.y,
                           2.0 * math.atan2(pose.orientation.z, pose.orientation.w)])
        first = g_node if first is None else first
        expected = se2.relative(integrated[stamp], integrated[odometry[0][0]])
        np.testing.assert_allclose(se2.relative(g_node, first), expected, rtol=0, atol=1e-9)
    # What it prints: the cycle's displacement from that odometry, and the model's.
    line = re.search(r'^  cycle 1 \(odometry\): +x = ([-+0-9.]+) m, y = ([-+0-9.]+) m', stdout,
                     re.M)
    assert line, stdout
    model_line = re.search(r'^  model \(planar_kinematics_gait\): x = ([-+0-9.]+) m', stdout,
                           re.M)
    config = config_from_file(CONFIG / 'swimmer_viscous.yaml')
    swimmer = swim(config, serpenoid(config.chain.joint_names, frequency=2.0))
    assert model_line and float(model_line.group(1)) == round(swimmer.displacements[0][0], 5)
    # The demo turns TF on: odom -> beta -> every published link frame, one TFMessage per
    # update.
    frames = {frame_id for frame_id, _, _ in model.topic_table().values()} - {'body'}
    assert recorded['/tf']
    for _, _, msg in recorded['/tf']:
        assert stamp_of(msg.transforms[0]) in joints
        # With the swimmer's odometry, odom -> body too.
        assert {t.header.frame_id for t in msg.transforms} == {'body', 'odom'}
        assert {t.child_frame_id for t in msg.transforms} == frames | {'body'}
    # The bag keeps the parameters it was made with; a replay with others is warned of.
    custom = yaml.safe_load((bag / 'metadata.yaml').read_text(encoding='utf-8'))[
        'rosbag2_bagfile_information']['custom_data']
    assert yaml.safe_load(custom['planar_kinematics/parameters']) == load_params_file(
        CONFIG / 'swimmer_viscous.yaml', 'planar_kinematics')
    assert yaml.safe_load(custom['planar_kinematics/overrides']) == {'tf.enabled': True}
    same = run_tool('planar_kinematics_bag', '--params', CONFIG / 'swimmer_viscous.yaml', bag,
                    '--table', tmp_path / 'same.parquet')
    assert same.returncode == 0 and 'warning' not in same.stderr, same.stderr
    other = run_tool('planar_kinematics_plot', '--params', CONFIG / 'floating_three_link.yaml',
                     '--bag', bag, '--output', tmp_path / 'other.png')
    warned = [line for line in other.stderr.splitlines() if 'recorded with other' in line]
    assert len(warned) == 1 and "physics.model: recorded 'viscous', here 'floating'" in warned[0]


def test_ctrl_c_stops_everything_cleanly(tmp_path, demo_processes):
    process = start_demo(tmp_path, '--cycles', '100')
    demo_processes['processes'].append(process)
    assert wait_for(lambda: re.search(r'^t = ', read_output(tmp_path, process)[0], re.M)
                    or process.poll() is not None, 60), read_output(tmp_path, process)
    assert process.poll() is None, read_output(tmp_path, process)
    children = children_of(process.pid)
    demo_processes['pids'] += children
    assert len(children) == 2, children     # kinematics_node and gait_driver
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=60) == 130
    stdout, stderr = read_output(tmp_path, process)
    assert 'Traceback' not in stdout + stderr, stdout + stderr
    assert 'interrupted; kinematics_node and gait_driver stopped' in stdout
    assert not [pid for pid in children if alive(pid)]
    # What was recorded until then is kept, and plotted.
    bag = REPO / re.search(r'^  bag:  (\S+)', stdout, re.M).group(1)
    assert read_bag(bag)['/body_frame/twist']
    png_size(REPO / re.search(r'^  plot: (\S+)', stdout, re.M).group(1))


def test_demo_runs_the_granular_swimmer_from_sysplotters_table(tmp_path, demo_processes):
    # config/granular_swimmer.yaml: physics.model table on the unedited .mat (the node's
    # numbers against sysplotter's are in test/locomotion/test_table.py).
    process = start_demo(tmp_path, '--config', 'config/granular_swimmer.yaml', '--cycles', '1',
                         '--frequency', '2')
    demo_processes['processes'].append(process)
    assert process.wait(timeout=120) == 0, read_output(tmp_path, process)
    stdout, stderr = read_output(tmp_path, process)
    assert 'Traceback' not in stderr and 'outside the grid' not in stdout + stderr, stderr
    recorded = read_bag(REPO / re.search(r'^  bag:  (\S+)', stdout, re.M).group(1))
    assert {'/body_frame/twist', '/odom', '/connection'} <= set(recorded)
    assert all(np.all(np.isfinite(xi_of(msg))) for _, _, msg in recorded['/body_frame/twist'])
    live = re.search(r'^  cycle 1 \(odometry\): +x = ([-+0-9.]+) m', stdout, re.M)
    model = re.search(r'^  model \(planar_kinematics_gait\): x = ([-+0-9.]+) m', stdout, re.M)
    assert live and model and float(model.group(1)) > 0.05, stdout
    # The live odometry (50 Hz zero-order hold) against the offline midpoint rule.
    assert float(live.group(1)) == pytest.approx(float(model.group(1)), rel=0.05), stdout


def test_embedded_config_is_the_swimmer_file(tmp_path):
    path = tmp_path / 'embedded.yaml'
    # Hand-written: the demo's embedded text itself is what is compared.
    path.write_text(demo.EMBEDDED_CONFIG, encoding='utf-8')
    assert load_params_file(path) == load_params_file(CONFIG / 'swimmer_viscous.yaml')
    assert yaml.safe_load(demo.EMBEDDED_CONFIG) == yaml.safe_load(
        (CONFIG / 'swimmer_viscous.yaml').read_text(encoding='utf-8'))


def test_config_is_found_in_the_source_tree():
    assert demo.find_config() == CONFIG / 'swimmer_viscous.yaml'


def test_environment_is_kept_or_confined():
    environ = {}
    note = demo.ros_environment(environ)
    assert environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert 1 <= int(environ['ROS_DOMAIN_ID']) <= 101
    assert 'localhost only' in note and 'picked' in note
    environ = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'ROS_DOMAIN_ID': '7'}
    demo.ros_environment(environ)
    assert environ == {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'ROS_DOMAIN_ID': '7'}


def test_command_prefers_the_console_script():
    assert demo.command('kinematics_node', 'planar_kinematics.ros.node') == [
        os.path.join(os.path.dirname(sys.executable), 'kinematics_node')]
    assert demo.command('no_such_script', 'planar_kinematics.ros.node') == [
        sys.executable, '-m', 'planar_kinematics.ros.node']

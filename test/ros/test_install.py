"""
The package as colcon installs it: files in the install tree, and the installed node running.

The package is copied into a workspace under a temporary directory (so that
no build/ or install/ lands in the repository) and built with the colcon of
this Python environment.  The installed ``kinematics_node`` is started the way
users start it, after ``source install/setup.bash``, with the installed config,
and must answer a joint state and body twist with the core's twists.
"""

import os
from pathlib import Path
import shutil
import subprocess
import sys

import numpy as np
import pytest
from support.model import Model
from support.tools import (assert_clean_error, BIN, CONFIG, input_records, read_bag, REPO, ros_env,
                           smooth_inputs, write_bag, xi_of)

pytestmark = pytest.mark.ros

COLCON = BIN / 'colcon'
PACKAGE = 'planar_kinematics'
SOURCES = ('setup.py', 'setup.cfg', 'package.xml', 'resource', 'planar_kinematics', 'config',
           'launch')
EXECUTABLES = ('kinematics_node', 'gait_driver', 'planar_kinematics_bag',
               'planar_kinematics_plot', 'planar_kinematics_fit')


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    """Build the package with colcon in a fresh workspace; return its install/ path."""
    if not COLCON.exists():
        pytest.skip(f'colcon is not installed in this environment ({COLCON})')
    workspace = tmp_path_factory.mktemp('colcon_ws')
    source = workspace / 'src' / PACKAGE
    source.mkdir(parents=True)
    for name in SOURCES:
        path = REPO / name
        if path.is_dir():
            shutil.copytree(path, source / name,
                            ignore=shutil.ignore_patterns('__pycache__', '*.pyc'))
        else:
            shutil.copy2(path, source / name)
    before = {name for name in ('build', 'install', 'log') if (REPO / name).exists()}
    result = subprocess.run(
        [str(COLCON), '--log-base', str(workspace / 'log'), 'build', '--base-paths',
         str(workspace / 'src'), '--build-base', str(workspace / 'build'), '--install-base',
         str(workspace / 'install')],
        cwd=workspace, env=ros_env(), stdin=subprocess.DEVNULL, capture_output=True, text=True,
        timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    assert {name for name in ('build', 'install', 'log') if (REPO / name).exists()} == before
    return workspace / 'install'


def sourced(install, command):
    """Return argv running ``command`` after sourcing the install's setup.bash."""
    return ['bash', '-c', f'source {install / "setup.bash"} && exec {command}']


def test_installed_files(install):
    prefix = install / PACKAGE
    for name in EXECUTABLES:
        executable = prefix / 'lib' / PACKAGE / name
        assert executable.is_file() and os.access(executable, os.X_OK), executable
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    share = prefix / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    assert sorted(p.name for p in (share / 'config').glob('*.yaml')) == sorted(
        p.name for p in CONFIG.glob('*.yaml'))
    # The measured connections, unedited, with their sources and licences.
    for path in (CONFIG / 'measured').iterdir():
        assert (share / 'config' / 'measured' / path.name).read_bytes() == path.read_bytes()
    assert (share / 'launch' / 'kinematics.launch.xml').is_file()
    assert (install / 'setup.bash').is_file()


def test_sourcing_the_install_uses_the_installed_package(install):
    result = subprocess.run(
        sourced(install, f'{sys.executable} -c "import planar_kinematics, '
                         'ament_index_python.packages as a; print(planar_kinematics.__file__); '
                         'print(a.get_package_share_directory(\'planar_kinematics\'))"'),
        cwd=install, env=ros_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    module, share = result.stdout.split()
    assert Path(module).is_relative_to(install), module
    assert Path(share) == install / PACKAGE / 'share' / PACKAGE


def test_installed_node_publishes_the_core_twists(install, processes, graph_of):
    config = install / PACKAGE / 'share' / PACKAGE / 'config' / 'three_link_swimmer.yaml'
    model = Model.from_file(config)
    ns = f'/installed_{os.getpid()}'
    node = processes.start(sourced(install, f'{PACKAGE}/lib/{PACKAGE}/kinematics_node '
                                            f'--ros-args --params-file {config} '
                                            f'-r __ns:={ns}'), 'node', cwd=install)
    # The node is the installed process: the graph is the probe and its executor only.
    graph = graph_of(start=False, topics=[ns + topic for topic in model.topic_table()],
                     name='install_probe', joint_topic=f'{ns}/joint_states',
                     twist_topic=f'{ns}/body_twist')
    probe = graph.probe
    received = {topic: probe.received[ns + topic] for topic in model.topic_table()}

    def spin_until(predicate, timeout):
        return graph.spin_until(lambda: predicate() or node.poll() is not None,
                                timeout) and predicate()

    r, r_dot, xi = [0.4, -0.7], [1.1, 0.3], [0.25, -0.05, 0.4]
    assert spin_until(lambda: probe.matched(), 30), processes.output(node)
    # Resend (new stamps) until answered: the node's inputs are best effort.
    for attempt in range(20):
        stamp = probe.send_twist(xi, 500.0 + attempt)
        graph.spin_for(0.05)
        probe.send_joints(model.joint_names, r, r_dot, stamp)
        if spin_until(lambda: all(received.values()), 1.0):
            break
    assert all(received.values()), processes.output(node)
    expected = model.expected(r, r_dot, xi)
    for topic, (frame_id, _, _) in model.topic_table().items():
        msg = received[topic][-1]
        assert msg.header.frame_id == frame_id
        np.testing.assert_allclose(xi_of(msg), expected[topic], rtol=0, atol=1e-12)


def test_installed_bag_tool_runs(install, tmp_path):
    model = Model.from_file(CONFIG / 'rp_arm.yaml')
    times, r, r_dot, _ = smooth_inputs(2, 5)
    bag = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    config = install / PACKAGE / 'share' / PACKAGE / 'config' / 'rp_arm.yaml'
    tool = f'{PACKAGE}/lib/{PACKAGE}/planar_kinematics_bag --params {config}'
    result = subprocess.run(sourced(install, f'{tool} {bag} {tmp_path / "out"}'), cwd=install,
                            env=ros_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert len(read_bag(tmp_path / 'out')['/body_frame/twist']) == 5
    result = subprocess.run(sourced(install, f'{tool} {tmp_path / "none"} {tmp_path / "o2"}'),
                            cwd=install, env=ros_env(), capture_output=True, text=True,
                            timeout=60)
    assert_clean_error(result, 'no such bag')

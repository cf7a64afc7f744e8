"""
The serpenoid gait and the gait_driver executable.

The gait's definition alpha_k(t) = A sin(omega t + k phi) is checked against
the formula written out here and its rate against finite differences; the
executable is run as a subprocess and what it publishes is checked by its
invariants (amplitude, phase lag between joints, phase advance between
messages), which hold whatever its start time.
"""

import math
import os

from geometry_msgs.msg import TwistStamped
import numpy as np
from planar_kinematics.locomotion.gait import FourierGait, Serpenoid
from planar_kinematics.pipeline.config.driver_config import driver_options, gait_from_values
import pytest
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState
from support.model import read_config, write_params
from support.tools import BIN, CONFIG

QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=500,
                 reliability=QoSReliabilityPolicy.RELIABLE,
                 durability=QoSDurabilityPolicy.VOLATILE)


# -- the gait -------------------------------------------------------------------------

def test_serpenoid_matches_its_definition():
    gait = gait_from_values({'joint_names': ['a', 'b', 'c'], 'amplitude': 0.7,
                             'frequency': 0.8, 'phase': 1.1})
    t = np.array([0.0, 0.31, 1.7, 12.25])
    r, r_dot = gait.joints(t)
    omega = 2.0 * math.pi * 0.8
    for k in range(3):
        np.testing.assert_allclose(r[:, k], 0.7 * np.sin(omega * t + 1.1 * k), atol=1e-15)
    h = 1e-6
    fd = (gait.joints(t + h)[0] - gait.joints(t - h)[0]) / (2 * h)
    np.testing.assert_allclose(r_dot, fd, atol=1e-7)


def _gait_and_options(values):
    gait = gait_from_values(values)
    return gait, driver_options(values, gait)


def test_gait_defaults_and_derived_values():
    gait, options = _gait_and_options({'chain.joint_names': ['alpha1', 'alpha2']})
    assert isinstance(gait, Serpenoid) and gait.joint_names == ('alpha1', 'alpha2')
    assert options.end_time is None and options.publish_twist
    gait, options = _gait_and_options({'chain.joint_names': ['q1'], 'joint_names': ['x', 'y'],
                                       'cycles': 3, 'frequency': 2, 'chain.base': 'fixed'})
    assert gait.joint_names == ('x', 'y')
    assert options.end_time == pytest.approx(1.5)
    assert not options.publish_twist
    assert _gait_and_options({'joint_names': ['x'], 'duration': 2.5})[1].end_time == 2.5
    # The driver's options are not the gait's: a gait holds its shape only.
    assert not hasattr(gait, 'rate') and not hasattr(gait, 'body_twist')


def test_gait_driver_sends_no_body_twist_for_the_connection():
    def publishes(source):
        return _gait_and_options({'joint_names': ['a'], 'twist.source': source})[1].publish_twist

    assert publishes('topic') and not publishes('connection')
    with pytest.raises(ValueError, match="twist.source = 'wind'"):
        publishes('wind')


def test_a_gait_file_ends_after_its_cycles_at_its_period(tmp_path):
    loop = FourierGait(('j0', 'j1'), 4.0, np.zeros(2), np.array([[0.5], [0.0]]),
                       np.array([[0.0], [0.5]]))
    gait = gait_from_values({'joint_names': ['j0', 'j1']}, loop)
    assert gait is loop
    assert driver_options({'cycles': 2.0}, gait).end_time == pytest.approx(8.0)


@pytest.mark.parametrize('values, words', [
    ({}, ['joint_names is empty', '--params-file']),
    ({'frequency': 0.0}, ['frequency = 0', 'positive']),
    ({'frequency': -2}, ['frequency = -2', 'positive']),
    ({'rate': 5000.0}, ['rate = 5000', 'in (0, 1000]']),
    ({'amplitude': 'big'}, ['amplitude', 'expected a number']),
    ({'amplitude': float('nan')}, ['amplitude', 'finite']),
    ({'cycles': 1, 'duration': 2}, ['cycles = 1 and duration = 2', 'not both']),
    ({'cycles': -1}, ['cycles = -1', '>= 0']),
    ({'body_twist': [1.0, 2.0]}, ['body_twist has 2 values, expected 3']),
    ({'joint_names': ['a', 'a']}, ['joint_names[1]', 'duplicate']),
    ({'wait_for_subscribers': -1}, ['wait_for_subscribers']),
    ({'chain.base': 'floating'}, ['chain.base']),
])
def test_bad_gait_parameters_are_named(values, words):
    if 'joint_names' not in values and values:
        values = {'joint_names': ['a', 'b'], **values}
    with pytest.raises(ValueError) as error:
        _gait_and_options(values)
    for word in words:
        assert word in str(error.value)


# -- the executable ---------------------------------------------------------------------

@pytest.mark.ros
def test_gait_driver_publishes_the_serpenoid(processes, graph_of):
    ns = f'/gait_test_{os.getpid()}'
    amplitude, frequency, phase, rate, duration = 0.6, 1.25, 0.9, 40.0, 1.0
    # No kinematics node: the graph's probe records what the driver publishes.
    graph = graph_of(start=False, name='gait_probe', subscribe={
        f'{ns}/joint_states': (JointState, QOS), f'{ns}/body_twist': (TwistStamped, QOS)})
    joints, twists = graph.messages[f'{ns}/joint_states'], graph.messages[f'{ns}/body_twist']
    driver = processes.start(
        [BIN / 'gait_driver', '--ros-args', '--params-file', CONFIG / 'three_link_swimmer.yaml',
         '-r', f'__ns:={ns}', '-p', f'amplitude:={amplitude}', '-p', f'frequency:={frequency}',
         '-p', f'phase:={phase}', '-p', f'rate:={rate}', '-p', f'duration:={duration}',
         '-p', 'wait_for_subscribers:=1', '-p', 'body_twist:=[0.3, -0.1, 0.05]'], 'driver')
    graph.spin_until(lambda: driver.poll() is not None, 30.0)
    graph.spin_for(0.4)   # the last messages
    output = processes.output(driver)
    assert driver.returncode == 0, output
    assert 'gait finished after 1 s' in output
    # At most duration * rate + 1 samples, within the duration; a loaded machine may tick
    # late or less (the stamps say when: the checks below use them, not a count).
    assert 2 <= len(joints) <= duration * rate + 1, len(joints)
    omega = 2 * math.pi * frequency
    times, phases = [], []
    for msg in joints:
        assert list(msg.name) == ['alpha1', 'alpha2']
        r, r_dot = np.array(msg.position), np.array(msg.velocity)
        np.testing.assert_allclose((r / amplitude) ** 2 + (r_dot / (amplitude * omega)) ** 2,
                                   1.0, atol=1e-9)
        phases.append(np.arctan2(r / amplitude, r_dot / (amplitude * omega)))
        # Relative to the first stamp: seconds since 1970 would lose microseconds.
        first = joints[0].header.stamp
        times.append((msg.header.stamp.sec - first.sec)
                     + 1e-9 * (msg.header.stamp.nanosec - first.nanosec))
    phases, times = np.array(phases), np.array(times)

    def wrapped(angle):
        return np.angle(np.exp(1j * angle))

    # Joint 1 leads joint 0 by phi; the phase advances by omega per second of stamp.
    np.testing.assert_allclose(wrapped(phases[:, 1] - phases[:, 0] - phase), 0.0, atol=1e-9)
    np.testing.assert_allclose(wrapped(np.diff(phases[:, 0]) - omega * np.diff(times)), 0.0,
                               atol=1e-9)
    # The first sample is the gait's t = 0: alpha_0 = A sin(0) = 0, rising (known to be
    # the first when all arrived; discovery on a busy machine may lose the first).
    if len(joints) == duration * rate + 1:
        assert abs(phases[0, 0]) < 1e-9
    assert times[-1] - times[0] <= duration + 1e-6
    # One twist per joint state, stamped alike (body_twist may match later than
    # joint_states, which the driver waits for: compare what arrived).
    assert twists
    assert {(m.header.stamp.sec, m.header.stamp.nanosec) for m in twists} <= {
        (m.header.stamp.sec, m.header.stamp.nanosec) for m in joints}
    for msg in twists:
        assert (msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z) == (0.3, -0.1,
                                                                                 0.05)


@pytest.mark.ros
@pytest.mark.parametrize('args, words', [
    (['-p', 'frequency:=-1.0'], ['invalid parameters: frequency = -1', 'must be positive']),
    (['-p', 'cycles:=2', '-p', 'duration:=3.0'], ['not both']),
    (['-p', 'amplitude:=wide'], ["amplitude = 'wide'", 'expected a number']),
])
def test_gait_driver_bad_parameter_is_a_clear_error(processes, args, words):
    driver = processes.start([BIN / 'gait_driver', '--ros-args', '--params-file',
                              CONFIG / 'three_link_swimmer.yaml', *args], 'driver')
    assert driver.wait(timeout=30) == 1
    output = processes.output(driver)
    assert 'Traceback' not in output, output
    for word in words:
        assert word in output, output


@pytest.mark.ros
def test_gait_driver_without_joint_names_says_how_to_give_them(processes):
    driver = processes.start([BIN / 'gait_driver'], 'driver')
    assert driver.wait(timeout=30) == 1
    output = processes.output(driver)
    assert 'Traceback' not in output
    assert 'joint_names is empty' in output and '--params-file' in output, output


# -- one params file for both nodes (the launch file passes it to both) -------------------

def _swimmer_file(tmp_path, key, then=()):
    """Write config/three_link_swimmer.yaml with its section keyed ``key``; return its path."""
    return write_params(tmp_path / 'chain.yaml', read_config('three_link_swimmer.yaml'),
                        key=key, then=then)


@pytest.mark.ros
@pytest.mark.parametrize('key', ['planar_kinematics', '/planar_kinematics', 'gait_driver',
                                 '/**'])
def test_gait_driver_reads_a_params_file_keyed_for_either_node(processes, tmp_path, key):
    path = _swimmer_file(tmp_path, key)
    driver = processes.start([BIN / 'gait_driver', '--ros-args', '--params-file', path,
                              '-p', 'duration:=0.1'], 'driver')
    assert driver.wait(timeout=30) == 0, processes.output(driver)
    output = processes.output(driver)
    # The chain's joints, from chain.joint_names of the file's one section.
    assert "serpenoid gait on ['alpha1', 'alpha2']" in output, output
    assert 'no section applies' not in output, output


@pytest.mark.ros
def test_gait_driver_keyed_by_its_namespace_reads_the_kinematics_section(processes, tmp_path):
    path = _swimmer_file(tmp_path, '/robot/planar_kinematics')
    driver = processes.start([BIN / 'gait_driver', '--ros-args', '--params-file', path,
                              '-p', 'duration:=0.1', '-r', '__ns:=/robot'], 'driver')
    assert driver.wait(timeout=30) == 0, processes.output(driver)
    assert "serpenoid gait on ['alpha1', 'alpha2']" in processes.output(driver)


@pytest.mark.ros
def test_gait_driver_with_no_section_for_either_node_names_both(processes, tmp_path):
    path = _swimmer_file(tmp_path, 'kinematics_node')
    driver = processes.start([BIN / 'gait_driver', '--ros-args', '--params-file', path],
                             'driver')
    assert driver.wait(timeout=30) == 1
    output = processes.output(driver)
    assert 'Traceback' not in output, output
    assert 'no section applies' in output and '"kinematics_node:"' in output, output
    assert '"gait_driver:", "planar_kinematics:" or "/**:"' in output, output


@pytest.mark.ros
def test_own_values_win_over_the_kinematics_section(ros_context, tmp_path):
    from planar_kinematics.ros.gait_driver import GaitDriver
    from rclpy.parameter import Parameter
    path = _swimmer_file(tmp_path, 'planar_kinematics', then=[
        ('gait_driver', {'amplitude': 0.25, 'frequency': 2.0}),
        ('planar_kinematics', {'amplitude': 0.7, 'rate': 20.0})])
    # In-process, rcl applies no file: the overrides stand for the driver's own section.
    driver = GaitDriver(params_files=[path], context=ros_context, parameter_overrides=[
        Parameter('amplitude', value=0.25), Parameter('chain.joint_names', value=['q1', 'q2'])])
    try:
        gait = driver.gait
        assert gait.amplitude == 0.25            # its own value over the kinematics section's
        assert gait.joint_names == ('q1', 'q2')  # its own, although the file has alpha1, alpha2
        assert driver.options.rate == 20.0       # the later planar_kinematics section's
        assert gait.frequency == 0.5             # the default: gait_driver sections are rcl's
    finally:
        driver.destroy_node()
    # A driver in another namespace does not read the un-namespaced kinematics section.
    with pytest.raises(ValueError, match='joint_names is empty'):
        GaitDriver(params_files=[path], context=ros_context, namespace='/elsewhere')

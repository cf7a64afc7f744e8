"""
No silent loss: the inputs' QoS, gaps on /diagnostics and in the log, honest staleness.

In-process tests drive a KinematicsNode from a probe on one executor, so what
arrives is what was sent: no timing in the assertions.  The load test runs the
node as a process beside two busy processes (one per core of the 2-core
machine it was written on) and publishes a gait cycle without waiting for
the node; the final odometry must then be within 1 % of the swimmer model's
(planar_kinematics.locomotion.swim: another integrator, 2000 steps), or the
node must have reported the gap.
"""

import math
import subprocess
import time

from diagnostic_msgs.msg import DiagnosticStatus
from nav_msgs.msg import Odometry
import numpy as np
from planar_kinematics.locomotion.gait import serpenoid
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.ros.qos import LOSSLESS_DEPTH
import pytest
from rclpy.qos import qos_profile_sensor_data, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from support.harness import spin_until, status_values as values
from support.model import read_config
from support.tools import CONFIG

pytestmark = pytest.mark.ros

RATE = 50.0
NAMES = ['alpha1', 'alpha2']
DEEP = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1000,
                  reliability=QoSReliabilityPolicy.RELIABLE)


def params_of(name, **changes):
    """Return the parameters of config/<name> (flattened), with changes."""
    return dict(read_config(name), **changes)


def swimmer_params(**changes):
    """Return the parameters of config/swimmer_viscous.yaml, the demo's, with changes."""
    return params_of('swimmer_viscous.yaml', **changes)


def load_graph(graph_of, params):
    """Return a Graph of the node on params, recording body_frame/twist (and odom if enabled)."""
    return graph_of(params, ['body_frame/twist'], name='load_probe', model=False,
                    subscribe={'odom': Odometry} if params.get('odometry.enabled') else {})


def send_gait(h, missing=(), count=60, start=10.0):
    """Send count samples of a 1 Hz serpenoid at RATE, leaving out ``missing``."""
    gait = serpenoid(NAMES, frequency=1.0)
    sent = 0
    for k in range(count):
        if k in missing:
            continue
        r, r_dot = gait.joints(np.array([k / RATE]))
        h.probe.send_joints(NAMES, r[0], r_dot[0], start + k / RATE)
        sent += 1
        h.spin_until(lambda: False, 0.0)
    assert h.spin_until(lambda: len(h.probe.received['body_frame/twist']) == sent)


def input_qos(h, topic):
    """
    Return (reliability as the ROS graph sees it, depth) of the node's subscription of topic.

    The depth is no discovery data: it is read from the subscription's QoS override
    parameter, which rclpy declares with the profile the subscription was made with.
    """
    depth = h.node.get_parameter(f'qos_overrides./{topic}.subscription.depth').value
    return h.subscription_qos(topic).reliability, depth


def test_inputs_that_must_not_be_lost_are_reliable_and_deep(graph_of):
    # The demo's config: connection and odometry, no body_twist subscription.
    h = load_graph(graph_of, swimmer_params())
    assert input_qos(h, 'joint_states') == (QoSReliabilityPolicy.RELIABLE, LOSSLESS_DEPTH)
    assert h.endpoints('body_twist', publishers=False) == []
    h.destroy()   # one node of the name at a time in the ROS graph
    # The body twist with odometry too; without odometry or connection the sensor profile.
    h = load_graph(graph_of, params_of('three_link_swimmer.yaml', **{'odometry.enabled': True}))
    assert input_qos(h, 'body_twist')[0] == QoSReliabilityPolicy.RELIABLE
    assert input_qos(h, 'joint_states')[0] == QoSReliabilityPolicy.RELIABLE
    h.destroy()
    h = load_graph(graph_of, params_of('three_link_swimmer.yaml', **{'odometry.enabled': False}))
    for topic in ('joint_states', 'body_twist'):
        assert input_qos(h, topic) == (QoSReliabilityPolicy.BEST_EFFORT,
                                       qos_profile_sensor_data.depth), topic


def test_an_override_changes_this_node_s_input_and_no_later_one(graph_of):
    # rclpy writes the overrides into the profile it is given: the node hands it a copy,
    # or the next subscription in the process (a listener, a node) would be reliable too.
    sensor = (qos_profile_sensor_data.reliability, qos_profile_sensor_data.depth)
    h = load_graph(graph_of, params_of('three_link_swimmer.yaml', **{
        'qos_overrides./joint_states.subscription.reliability': 'reliable',
        'qos_overrides./joint_states.subscription.depth': 7}))
    assert input_qos(h, 'joint_states') == (QoSReliabilityPolicy.RELIABLE, 7)
    assert (qos_profile_sensor_data.reliability, qos_profile_sensor_data.depth) == sensor
    h.destroy()
    h = load_graph(graph_of, params_of('three_link_swimmer.yaml'))
    assert input_qos(h, 'joint_states') == (QoSReliabilityPolicy.BEST_EFFORT,
                                            qos_profile_sensor_data.depth)


def test_a_later_change_keeps_the_qos_and_says_so(graph_of):
    h = load_graph(graph_of, params_of('three_link_swimmer.yaml'))
    h.set_parameters({'odometry.enabled': True})
    assert h.wait_warning('input QoS chosen at start-up')
    h.spin_for(0.1)   # a subscription made again would be in the graph by now
    assert h.subscription_qos('joint_states').reliability == QoSReliabilityPolicy.BEST_EFFORT


def test_a_best_effort_publisher_is_told_why_it_cannot_connect(graph_of):
    h = load_graph(graph_of, swimmer_params())
    publisher = h.probe.node.create_publisher(JointState, 'joint_states',
                                              qos_profile_sensor_data)
    assert h.spin_until(lambda: h.probe.warnings('incompatible QoS'), 5.0), [
        log.msg for log in h.probe.logs]
    text = h.probe.warnings('joint_states', 'incompatible QoS')[0]
    assert 'qos_overrides./joint_states.subscription.reliability: best_effort' in text
    h.probe.node.destroy_publisher(publisher)


def test_connection_mode_reports_no_stale_body_twist(graph_of):
    h = load_graph(graph_of, swimmer_params(**{'twist.timeout': 0.1}))
    send_gait(h, count=30)
    send_gait(h, count=30, start=10.6)
    status = h.wait_status(lambda s: values(s).get('updates') == '60')
    assert 'body_twist' not in status.message, status.message
    assert values(status)['stale inputs'] in ('none', 'joint_states')
    assert values(status)['body_twist rate (Hz)'] == 'not used'
    assert not [s for s in h.statuses() if 'body_twist' in s.message]


def test_joint_states_of_other_names_are_warned_with_both_lists(graph_of):
    h = load_graph(graph_of, swimmer_params())
    h.probe.send_joints(['joint1', 'joint2'], [0.1, 0.2], [0.0, 0.0], 10.0)
    assert h.wait_warning('name no chain joint')
    assert h.probe.warnings('name no chain joint') == [
        'joint_states name no chain joint: received [joint1, joint2], the chain expects '
        '[alpha1, alpha2] (chain.joint_names); ignored']


def test_a_gap_is_counted_logged_and_grows_the_odometry_covariance(graph_of):
    h = load_graph(graph_of, swimmer_params())
    send_gait(h, missing=range(30, 35))
    # The counts, not the level: a stale or a dropped input that a busy machine may cause
    # comes first in the level rules (the gap's WARN line: test/pipeline/runtime/test_gaps.py).
    status = h.wait_status(lambda s: values(s).get('joint_states gaps') == '1')
    assert status.level == DiagnosticStatus.WARN
    v = values(status)
    assert v['joint_states missed in gaps'] == '5' and v['odometry crossed gaps'] == '1'
    assert v['joint_states longest gap (s)'] == f'{6 / RATE:.3f}'
    warning, = h.probe.warnings('joint_states gap')
    assert f'between stamps {10.0 + 29 / RATE:.3f} s and {10.0 + 35 / RATE:.3f} s' in warning
    assert 'about 5 missed' in warning and 'pose covariance grew' in warning
    odometry = h.messages['odom']
    assert h.spin_until(lambda: len(odometry) == 55)
    before, after = (odometry[k].pose.covariance for k in (29, 30))
    assert before[0] == before[7] == before[35] == 0.0
    assert after[0] > 0.0 and after[0] == after[7] and after[35] > 0.0
    assert list(odometry[-1].pose.covariance) == list(after)


# -- under load -----------------------------------------------------------------------

@pytest.fixture
def busy_cores():
    """Two busy processes for the test's duration; always killed."""
    started = []
    try:
        for _ in range(2):
            started.append(subprocess.Popen(['yes'], stdout=subprocess.DEVNULL,
                                            stdin=subprocess.DEVNULL))
        yield started
    finally:
        for process in started:
            process.kill()
            process.wait(timeout=10)


def test_odometry_under_load_is_right_or_the_gap_is_reported(node_process, graph_of, busy_cores):
    config = config_from_file(CONFIG / 'swimmer_viscous.yaml')
    gait = serpenoid(NAMES, frequency=1.0)
    model = swim(config, gait).displacements[0]
    node = node_process('--ros-args', '--params-file', str(CONFIG / 'swimmer_viscous.yaml'))
    graph = graph_of(start=False, name='load_driver', subscribe={'odom': (Odometry, DEEP)})
    probe, executor = graph.probe, graph.executor
    # The whole burst fits the publisher's history too (reliable resends from it).
    probe.node.destroy_publisher(probe.joint_pub)
    probe.joint_pub = probe.node.create_publisher(JointState, 'joint_states', DEEP)
    odometry = graph.messages['odom']
    assert spin_until(executor, graph.matched, 30.0), node.output()
    # Matched on both sides: one answered message, then the odometry starts afresh
    # (a first message lost to discovery has no stamp before it to show the gap).
    reset = probe.node.create_client(Trigger, 'odometry/reset')
    r, r_dot = gait.joints(np.array([0.0]))
    probe.send_joints(NAMES, r[0], r_dot[0], 9.0)
    assert spin_until(executor, lambda: odometry, 30.0), node.output()
    assert reset.wait_for_service(timeout_sec=10.0)
    future = reset.call_async(Trigger.Request())
    assert spin_until(executor, future.done, 10.0) and future.result().success
    odometry.clear()
    count = int(RATE / gait.frequency) + 1   # one cycle, both ends
    last = 10.0 + (count - 1) / RATE
    start = time.monotonic()
    for k in range(count):   # as fast as it goes: no waiting for the node
        r, r_dot = gait.joints(np.array([k / RATE]))
        probe.send_joints(NAMES, r[0], r_dot[0], 10.0 + k / RATE)
    sent = time.monotonic() - start

    def final():
        return [m for m in odometry
                if abs(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec - last) < 1e-6]
    done = spin_until(executor, final, 30.0)
    spin_until(executor, lambda: graph.statuses() and values(graph.statuses()[-1]).get('updates')
               == str(len(odometry)), 3.0)
    gaps = [s for s in graph.statuses() if int(values(s).get('joint_states gaps', '0'))]
    x = final()[-1].pose.pose.position.x if done else math.nan
    within = done and abs(x - model[0]) < 0.01 * abs(model[0])
    print(f'sent {count} in {sent * 1e3:.1f} ms under two busy processes; answered '
          f'{len(odometry)}; final x = {x:.6f} m, model {model[0]:.6f} m; gaps reported: '
          f'{bool(gaps)}')
    assert within or gaps, (x, model[0], len(odometry), node.output())
    if len(odometry) < count:   # something was lost: it must have been reported
        assert gaps, (len(odometry), [(s.level, s.message) for s in graph.statuses()])

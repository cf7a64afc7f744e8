"""
A min_perturbation table is computed off the parameter and robot_description callbacks.

The node's table builder is replaced by one that waits on a gate the test
opens, so that "while it computes" is a state the test holds, not a timing:
the parameter change returns with the gate shut, outputs keep coming from the
old configuration, and the new one is served once the gate opens.  Which
configuration served a message is told by the body frame's twist, compared
with :class:`~planar_kinematics.pipeline.runtime.update.Pipeline` run on each
configuration (the numbers themselves are checked in test_min_perturbation.py
and test_swimmer_pipeline.py).  The decisions themselves (which configuration, which
parameters go back) are held in test/pipeline/runtime/test_manager.py without rclpy; here
the node's wiring of them: parameter results, topics, log lines.
"""

import numpy as np
from planar_kinematics.locomotion import min_perturbation
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from std_msgs.msg import String
from support.gated_tables import GATE_TIMEOUT, GatedBuilder, serial_urdf, SWIMMER, TABLE
from support.harness import spin_for, spin_until, stamp_msg

pytestmark = pytest.mark.ros

R, R_DOT = [0.2, -0.1], [0.5, 0.3]
# As robot_state_publisher publishes robot_description.
LATCHED = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                     reliability=QoSReliabilityPolicy.RELIABLE,
                     durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


@pytest.fixture
def graph(graph_of):
    """Return (node, probe, executor) on SWIMMER (com_mean), matched."""
    made = graph_of(SWIMMER, ['body_frame/twist'])
    assert made.spin_until(lambda: made.probe.matched(twist=False))
    return made.node, made.probe, made.executor


def _expected_beta(params):
    update = Pipeline(build_config(params)).joint_state(1.0, SWIMMER['chain.joint_names'], R,
                                                        R_DOT)
    assert update.outcome == PUBLISHED
    return np.array(update.beta)


def _beta_at(probe, executor, t):
    stamp = probe.send_joints(SWIMMER['chain.joint_names'], R, R_DOT, stamp_msg(t))
    assert spin_until(executor, lambda: probe.outputs_at(stamp))
    twist = probe.outputs_at(stamp)['body_frame/twist'].twist
    return np.array([twist.linear.x, twist.linear.y, twist.angular.z])


def _infos(probe, *words):
    return [log.msg for log in probe.logs if all(w in log.msg for w in words)]


def test_change_needing_a_table_returns_at_once_and_switches_when_ready(graph, monkeypatch):
    node, probe, executor = graph
    builder = GatedBuilder()
    monkeypatch.setattr(min_perturbation, 'load_or_compute', builder)
    result = node.set_parameters_atomically([Parameter(name, value=value)
                                             for name, value in TABLE.items()])
    # Returned with the gate shut: the callback did not compute the table.
    assert result.successful, result.reason
    assert not builder.finished.is_set()
    assert node.get_parameter('body_frame.type').value == 'min_perturbation'
    assert spin_until(executor, lambda: _infos(probe, 'computing it', '7^2 nodes',
                                               'serving the current configuration'))
    # Meanwhile the old configuration (com_mean) serves.
    old, new = _expected_beta(SWIMMER), None
    np.testing.assert_allclose(_beta_at(probe, executor, 1.0), old, rtol=0, atol=1e-12)
    builder.gate.set()
    assert spin_until(executor, lambda: _infos(probe, 'min_perturbation table ready'))
    new = _expected_beta(dict(SWIMMER, **TABLE))   # the table the node cached
    assert np.max(np.abs(new - old)) > 1e-3        # the two frames are told apart
    np.testing.assert_allclose(_beta_at(probe, executor, 2.0), new, rtol=0, atol=1e-12)
    assert builder.calls == 1
    # Back and forth: the table is cached now, the change is served at once.
    (result,) = node.set_parameters([Parameter('body_frame.type', value='com_mean')])
    assert result.successful
    np.testing.assert_allclose(_beta_at(probe, executor, 3.0), old, rtol=0, atol=1e-12)
    (result,) = node.set_parameters([Parameter('body_frame.type', value='min_perturbation')])
    assert result.successful
    np.testing.assert_allclose(_beta_at(probe, executor, 4.0), new, rtol=0, atol=1e-12)
    assert builder.calls == 1


def test_invalid_change_is_refused_at_once_without_computing(graph, monkeypatch):
    node, probe, executor = graph
    builder = GatedBuilder()
    monkeypatch.setattr(min_perturbation, 'load_or_compute', builder)
    changes = dict(TABLE, **{'twist.timeout': -1.0})
    results = node.set_parameters_atomically([Parameter(name, value=value)
                                              for name, value in changes.items()])
    assert not results.successful and 'twist.timeout = -1.0' in results.reason
    result = node.set_parameters_atomically([
        Parameter('body_frame.type', value='min_perturbation'),
        Parameter('body_frame.min_perturbation.points', value=2)])
    assert not result.successful and 'points = 2' in result.reason
    assert builder.calls == 0
    np.testing.assert_allclose(_beta_at(probe, executor, 1.0), _expected_beta(SWIMMER),
                               rtol=0, atol=1e-12)


def test_a_table_that_cannot_be_used_puts_the_parameters_back(graph, monkeypatch):
    node, probe, executor = graph
    builder = GatedBuilder(ValueError('body_frame.min_perturbation.range = 0.6: the '
                                      'minimum-perturbation frame on this grid is not finite'))
    monkeypatch.setattr(min_perturbation, 'load_or_compute', builder)
    assert node.set_parameters_atomically([Parameter(name, value=value)
                                           for name, value in TABLE.items()]).successful
    builder.gate.set()
    assert spin_until(executor, lambda: probe.warnings('not finite', 'keeping the current'))
    assert spin_until(executor, lambda: node.get_parameter('body_frame.type').value
                      == 'com_mean')
    assert node.get_parameter('body_frame.min_perturbation.points').value == 31
    np.testing.assert_allclose(_beta_at(probe, executor, 3.0), _expected_beta(SWIMMER),
                               rtol=0, atol=1e-12)


def test_a_change_needing_no_table_supersedes_the_one_computing(graph, monkeypatch):
    node, probe, executor = graph
    builder = GatedBuilder()
    monkeypatch.setattr(min_perturbation, 'load_or_compute', builder)
    assert node.set_parameters_atomically([Parameter(name, value=value)
                                           for name, value in TABLE.items()]).successful
    (result,) = node.set_parameters([Parameter('body_frame.type', value='centered')])
    assert result.successful
    centered = _expected_beta(dict(SWIMMER, **{'body_frame.type': 'centered'}))
    np.testing.assert_allclose(_beta_at(probe, executor, 3.0), centered, rtol=0, atol=1e-12)
    builder.gate.set()
    assert builder.finished.wait(GATE_TIMEOUT)
    spin_for(executor, 0.3)   # the node looks at the finished table meanwhile
    assert not _infos(probe, 'min_perturbation table ready')
    np.testing.assert_allclose(_beta_at(probe, executor, 4.0), centered, rtol=0, atol=1e-12)


def test_a_robot_description_needing_a_table_is_computed_aside(graph_of, monkeypatch):
    params = dict(TABLE, **{'chain.description': 'urdf', 'chain.end_link_length': 0.3,
                            'twist.source': 'connection'})
    graph = graph_of(params)
    probe, executor = graph.probe, graph.executor
    publisher = probe.node.create_publisher(String, 'robot_description', LATCHED)
    builder = GatedBuilder()
    monkeypatch.setattr(min_perturbation, 'load_or_compute', builder)
    try:
        publisher.publish(String(data=serial_urdf([0.3, 0.4, 0.3])))
        assert spin_until(executor, lambda: _infos(probe, 'computing it'))
        assert not builder.finished.is_set()
        builder.gate.set()
        assert spin_until(executor, lambda: _infos(
            probe, "chain of 3 links ['l1', 'l2', 'l3'], body frame min_perturbation"))
        # Another chain: the first one serves until the second's table is ready.
        builder.gate.clear()
        builder.finished.clear()
        publisher.publish(String(data=serial_urdf([0.5, 0.2, 0.3])))
        assert spin_until(executor, lambda: len(_infos(probe, 'computing it')) == 2)
        assert not _infos(probe, 'robot_description changed')
        builder.gate.set()
        assert spin_until(executor, lambda: _infos(probe, 'robot_description changed'))
        assert builder.calls == 2
    finally:
        builder.gate.set()

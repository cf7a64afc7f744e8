"""
The node's configuration decisions (planar_kinematics.pipeline.runtime.manager), without rclpy.

Each event the node passes in (its start, a parameter change, a
robot_description, a look at the table computed aside) gives a Decision, held
here to what the node must do with it: answer the change, switch or keep the
configuration, log, put parameters back.  The table builder waits on a gate the
test opens, so that "while it computes" is a state the test holds, not a timing.
"""

import subprocess
import sys
import time

import numpy as np
from planar_kinematics.locomotion import min_perturbation
from planar_kinematics.pipeline.config.schema import PARAMETERS
from planar_kinematics.pipeline.runtime.manager import ConfigManager, ERROR, INFO, UNSET, WARNING
import pytest
from support.gated_tables import GATE_TIMEOUT, GatedBuilder, serial_urdf, SWIMMER, TABLE

URDF = {'chain.description': 'urdf', 'chain.end_link_length': 0.3}


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


@pytest.fixture
def builder(monkeypatch):
    gated = GatedBuilder()
    monkeypatch.setattr(min_perturbation, 'load_or_compute', gated)
    yield gated
    gated.gate.set()


def values(*sections):
    """Return every parameter's value as the node holds it: [] for an empty default."""
    out = {name: [] if spec.default is None else spec.default
           for name, spec in PARAMETERS.items()}
    for section in sections:
        out.update(section)
    return out


def started(*sections):
    manager = ConfigManager(log=print)
    decision = manager.start(values(*sections), lambda level, text: None)
    return manager, decision


def poll(manager, current):
    """Look at the table until it is done; return that look's decision."""
    deadline = time.monotonic() + GATE_TIMEOUT
    while time.monotonic() < deadline:
        decision = manager.table_poll(current)
        if decision is not None:
            return decision
        time.sleep(0.005)
    raise AssertionError('the table never finished')


def texts(decision, level=None):
    return [text for lv, text in decision.logs if level in (None, lv)]


def test_the_manager_runs_without_rclpy():
    code = ('import sys; import planar_kinematics.pipeline.runtime.manager; '
            'sys.exit("rclpy" in sys.modules)')
    assert subprocess.run([sys.executable, '-c', code]).returncode == 0


def test_start_serves_the_parameters_config_and_refuses_bad_ones():
    manager, decision = started(SWIMMER)
    assert decision.config is manager.config
    assert decision.config.body_frame.frame.kind == 'com_mean'
    assert decision.values['chain.joint_names'] == SWIMMER['chain.joint_names']
    with pytest.raises(ValueError, match='twist.timeout = -1.0'):
        ConfigManager(log=print).start(values(SWIMMER, {'twist.timeout': -1.0}),
                                       lambda level, text: None)


def test_start_computes_its_table_at_once_and_says_so_first(builder):
    said = []
    builder.gate.set()
    manager = ConfigManager(log=print)
    decision = manager.start(values(SWIMMER, TABLE), lambda *line: said.append(line))
    assert decision.config.body_frame.frame.kind == 'min_perturbation' and not manager.computing
    assert said and said[0][0] == INFO and 'computing it before the first update' in said[0][1]


def test_a_change_needing_a_table_is_accepted_at_once_and_served_when_ready(builder):
    manager, start = started(SWIMMER)
    new = values(SWIMMER, TABLE)
    decision = manager.parameters(TABLE, new)
    # Accepted with the gate shut: nothing computed, the old configuration serves.
    assert decision.accepted and decision.config is None and manager.computing
    assert any('7^2 nodes' in t and 'serving the current configuration' in t
               for t in texts(decision, INFO))
    assert manager.config is start.config and manager.table_poll(new) is None
    builder.gate.set()
    ready = poll(manager, new)
    assert ready.config.body_frame.frame.kind == 'min_perturbation'
    assert manager.config is ready.config
    assert texts(ready, INFO) == ['min_perturbation table ready: switched to the new '
                                  'configuration', 'parameters changed: ' + ', '.join(TABLE)]
    assert not manager.computing and builder.calls == 1
    # Back and forth: the table is cached now, the change is served at once.
    back = manager.parameters({'body_frame.type': 'com_mean'},
                              dict(new, **{'body_frame.type': 'com_mean'}))
    assert back.config.body_frame.frame.kind == 'com_mean'
    again = manager.parameters({'body_frame.type': 'min_perturbation'}, new)
    assert again.config.body_frame.frame.kind == 'min_perturbation' and builder.calls == 1


def test_an_invalid_change_is_refused_at_once_without_computing(builder):
    manager, start = started(SWIMMER)
    changes = dict(TABLE, **{'twist.timeout': -1.0})
    decision = manager.parameters(changes, values(SWIMMER, changes))
    assert not decision.accepted and 'twist.timeout = -1.0' in decision.reason
    points = {'body_frame.type': 'min_perturbation', 'body_frame.min_perturbation.points': 2}
    decision = manager.parameters(points, values(SWIMMER, points))
    assert not decision.accepted and 'points = 2' in decision.reason
    assert builder.calls == 0 and manager.config is start.config and not manager.computing


def test_a_parameter_cannot_be_unset():
    manager, _ = started(SWIMMER)
    decision = manager.parameters({'twist.timeout': UNSET}, values(SWIMMER))
    assert not decision.accepted
    assert decision.reason == 'twist.timeout cannot be unset; set it to [] or a value instead'


def test_a_change_of_no_declared_parameter_is_accepted_as_it_is():
    manager, start = started(SWIMMER)
    decision = manager.parameters({'use_sim_time': True}, values(SWIMMER))
    assert decision.accepted and decision.config is None and not decision.logs


def test_a_table_that_cannot_be_used_puts_the_parameters_back(builder):
    builder.outcome = ValueError('body_frame.min_perturbation.range = 0.6: the '
                                 'minimum-perturbation frame on this grid is not finite')
    manager, start = started(SWIMMER)
    new = values(SWIMMER, TABLE)
    assert manager.parameters(TABLE, new).accepted
    builder.gate.set()
    refused = poll(manager, new)
    assert refused.config is None and manager.config is start.config
    assert texts(refused, ERROR) == [f'{builder.outcome}: keeping the current configuration '
                                     'and its parameters']
    # Exactly the changed parameters, back to the served configuration's values.
    assert refused.revert == {name: start.values[name] for name in TABLE}


def test_a_change_needing_no_table_supersedes_the_one_computing(builder):
    manager, _ = started(SWIMMER)
    new = values(SWIMMER, TABLE)
    assert manager.parameters(TABLE, new).accepted
    centered = dict(new, **{'body_frame.type': 'centered'})
    decision = manager.parameters({'body_frame.type': 'centered'}, centered)
    assert decision.config.body_frame.frame.kind == 'centered'
    builder.gate.set()
    late = poll(manager, centered)
    assert late.config is None and not late.logs and not manager.computing
    assert manager.config.body_frame.frame.kind == 'centered'


def test_a_second_request_for_the_same_table_waits_for_the_one_under_way(builder):
    manager, _ = started(SWIMMER)
    new = values(SWIMMER, TABLE)
    manager.parameters(TABLE, new)
    again = manager.parameters({'twist.timeout': 0.5}, dict(new, **{'twist.timeout': 0.5}))
    assert again.accepted and not again.logs   # no second computation, no second line
    builder.gate.set()
    ready = poll(manager, new)
    assert ready.config.twist.timeout == 0.5 and builder.calls == 1


def test_the_chain_waits_for_robot_description_and_takes_a_valid_one():
    manager, decision = started(SWIMMER, URDF)
    assert decision.config is None and manager.waits_for_description(values(SWIMMER, URDF))
    # Parameters changed meanwhile: taken, checked on the description's arrival.
    assert manager.parameters({'twist.timeout': 0.5}, values(SWIMMER, URDF)).accepted
    refused = manager.description('<robot', values(SWIMMER, URDF))
    assert refused.description == 'refused' and refused.config is None
    assert texts(refused, WARNING)[0].startswith('robot_description refused, still waiting '
                                                 'for a valid one: ')
    first = manager.description(serial_urdf([0.3, 0.4, 0.3]), values(SWIMMER, URDF))
    assert first.description == 'accepted' and first.first_chain
    assert list(first.config.chain.link_names) == ['l1', 'l2', 'l3']
    assert texts(first, INFO) == ["mobile chain of 3 links ['l1', 'l2', 'l3'], body frame "
                                  'com_mean, publishing 3 link twists, xi from the local '
                                  'connection (viscous model)']
    again = manager.description(serial_urdf([0.3, 0.4, 0.3]), values(SWIMMER, URDF))
    assert again.description == 'ignored' and again.config is None
    second = manager.description(serial_urdf([0.5, 0.2, 0.3]), values(SWIMMER, URDF))
    assert not second.first_chain and texts(second, INFO) == [
        "robot_description changed: chain of 3 links ['l1', 'l2', 'l3']"]
    bad = manager.description('<robot', values(SWIMMER, URDF))
    assert texts(bad, WARNING)[0].startswith('robot_description refused, keeping the '
                                             'previous chain: ')
    np.testing.assert_allclose(manager.config.chain.link_lengths, [0.5, 0.2, 0.3], atol=1e-12)


def test_a_robot_description_is_ignored_while_the_parameter_holds_one():
    manager, decision = started(SWIMMER, URDF, {'robot_description': serial_urdf([0.3, 0.4, 0.3])})
    assert decision.config is not None
    ignored = manager.description(serial_urdf([0.5, 0.2, 0.3]), values(
        SWIMMER, URDF, {'robot_description': serial_urdf([0.3, 0.4, 0.3])}))
    assert ignored.description == 'ignored' and ignored.config is None
    assert manager.robot_description == serial_urdf([0.5, 0.2, 0.3])   # kept for later


def test_a_robot_description_needing_a_table_is_computed_aside(builder):
    params = values(SWIMMER, URDF, TABLE)
    manager, _ = started(SWIMMER, URDF, TABLE)
    decision = manager.description(serial_urdf([0.3, 0.4, 0.3]), params)
    assert decision.description == 'accepted' and decision.config is None
    assert manager.computing and manager.config is None
    builder.gate.set()
    ready = poll(manager, params)
    assert ready.first_chain and ready.config.body_frame.frame.kind == 'min_perturbation'
    assert texts(ready, INFO)[0] == ('min_perturbation table ready: switched to the new '
                                     'configuration')
    assert texts(ready, INFO)[1].startswith("mobile chain of 3 links ['l1', 'l2', 'l3']")
    # Another chain: the first serves until the second's table is ready.
    builder.gate.clear()
    manager.description(serial_urdf([0.5, 0.2, 0.3]), params)
    np.testing.assert_allclose(manager.config.chain.link_lengths, [0.3, 0.4, 0.3], atol=1e-12)
    builder.gate.set()
    second = poll(manager, params)
    assert not second.first_chain
    np.testing.assert_allclose(manager.config.chain.link_lengths, [0.5, 0.2, 0.3], atol=1e-12)
    assert builder.calls == 2


def _serving_d1_while_d2_computes(builder):
    params = values(SWIMMER, URDF, TABLE)
    manager, _ = started(SWIMMER, URDF, TABLE)
    d1 = serial_urdf([0.3, 0.4, 0.3])
    manager.description(d1, params)
    builder.gate.set()
    poll(manager, params)
    builder.gate.clear()
    assert manager.description(serial_urdf([0.5, 0.2, 0.3]), params).description == 'accepted'
    return manager, params, d1


def test_a_change_while_a_description_computes_builds_on_that_description(builder):
    # The description waiting for its table is the newest: a parameter change made
    # meanwhile must not bring back the one served before it.
    manager, params, _ = _serving_d1_while_d2_computes(builder)
    changed = {**params, 'frame_prefix': 'r1/'}
    manager.parameters({'frame_prefix': 'r1/'}, changed)
    builder.gate.set()
    if manager.computing:
        poll(manager, changed)
    np.testing.assert_allclose(manager.config.chain.link_lengths, [0.5, 0.2, 0.3], atol=1e-12)
    assert manager.config.frame_prefix == 'r1/'


def test_the_served_description_again_supersedes_the_one_computing(builder):
    # D1 served, D2 computing, then D1 republished: D1 is the newest, D2 must not follow.
    manager, params, d1 = _serving_d1_while_d2_computes(builder)
    again = manager.description(d1, params)
    assert again.description == 'accepted'
    builder.gate.set()
    if manager.computing:
        poll(manager, params)
    np.testing.assert_allclose(manager.config.chain.link_lengths, [0.3, 0.4, 0.3], atol=1e-12)


def test_a_robot_description_whose_table_cannot_be_used_is_refused_in_its_own_line(builder):
    builder.outcome = ValueError('the minimum-perturbation frame on this grid is not finite')
    params = values(SWIMMER, URDF, TABLE)
    manager, _ = started(SWIMMER, URDF, TABLE)
    assert manager.description(serial_urdf([0.3, 0.4, 0.3]), params).description == 'accepted'
    builder.gate.set()
    refused = poll(manager, params)
    assert refused.description is None and refused.revert is None and manager.config is None
    assert texts(refused, WARNING) == ['robot_description refused, still waiting for a valid '
                                       f'one: {builder.outcome}']

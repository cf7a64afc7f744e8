"""
Process tests: the installed ``kinematics_node`` as a subprocess, a probe in the test.

The probe publishes joint states (and body twists for a mobile chain) and checks
the outputs against the core and finite differences; startup failures, SIGINT,
namespaces, remapping and the SetParameters service are exercised on the real
executable.  Subprocesses are killed in the ``node_process`` fixture's teardown.
"""

import os
import time

import numpy as np
import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from support.chains import THREE_LINK
from support.harness import NODE_EXECUTABLE
from support.model import CONFIG_DIR, model, read_config, write_params
from support.oracles import check_outputs

pytestmark = pytest.mark.ros

DISCOVERY_TIMEOUT = 20.0
EXIT_TIMEOUT = 20.0


def config_path(name):
    """Return the path of config/<name>."""
    return os.path.join(CONFIG_DIR, name)


class Remote:
    """
    A Graph without a node talking to one node subprocess; topics under a namespace.

    :param graph_of: conftest's factory: the graph (probe and executor) is torn down after
    """

    def __init__(self, graph_of, process, params, namespace='', joint_topic=None):
        self.process = process
        self.model = model(params)
        self.ns = namespace.rstrip('/')
        self.topics = [f'{self.ns}/{t}' for t in self.model.topics()]
        self.graph = graph_of(start=False, topics=self.topics,
                              joint_topic=joint_topic or f'{self.ns}/joint_states',
                              twist_topic=f'{self.ns}/body_twist')
        self.probe = self.graph.probe
        self.clock = 100.0
        matched = self.graph.spin_until(
            lambda: self.probe.matched(twist=self.model.mobile) or not process.alive(),
            DISCOVERY_TIMEOUT)
        assert process.alive(), f'node exited early:\n{process.output()}'
        assert matched, f'no match with the node within {DISCOVERY_TIMEOUT} s'

    def exchange(self, r, r_dot, xi=None, timeout=15.0):
        """
        Send the same joint state (and twist) with new stamps until answered.

        The node's subscriptions may match a little after the probe's
        publishers do, so a first message can be lost; every round carries the
        same values, so any answered round must carry the same twists.
        Return (outputs by relative topic, the stamp answered).
        """
        deadline = time.monotonic() + timeout
        # Stamps never repeat between exchanges, so that old answers cannot match.
        self.clock += 100.0
        start, k = self.clock, 0
        sent = []
        while time.monotonic() < deadline and self.process.alive():
            t = start + k / 64.0
            if self.model.mobile:
                self.probe.send_twist(xi, t)
            sent.append(self.probe.send_joints(self.model.joint_names, r, r_dot, t))
            k += 1
            self.graph.spin_until(lambda: any(
                len(self.probe.outputs_at(s, self.topics)) == len(self.topics) for s in sent),
                0.1)
            for s in sent:
                got = self.probe.outputs_at(s, self.topics)
                if len(got) == len(self.topics):
                    return {t[len(self.ns) + 1:]: m for t, m in got.items()}, s
        pytest.fail(f'no complete answer within {timeout} s:\n{self.process.output()}')

    def check(self, rng):
        """Exchange random values once and check the answer."""
        n = len(self.model.joint_names)
        r = rng.uniform(0.2, 1.0, n) * rng.choice([-1.0, 1.0], n)
        r_dot = rng.uniform(-1.0, 1.0, n)
        xi = rng.uniform(-1.0, 1.0, 3)
        outputs, stamp = self.exchange(r, r_dot, xi)
        check_outputs(self.model, outputs, r, r_dot, xi, stamp)
        return outputs


@pytest.fixture
def remote(graph_of):
    """Return a factory of :class:`Remote` (their graphs are graph_of's: torn down after)."""
    return lambda *args, **kwargs: Remote(graph_of, *args, **kwargs)


def assert_no_traceback(process):
    """Assert that the process printed no Python traceback."""
    text = process.output()
    assert 'Traceback' not in text, text


def test_executable_is_installed():
    assert os.access(NODE_EXECUTABLE, os.X_OK), NODE_EXECUTABLE


@pytest.mark.parametrize('config', ['rp_arm.yaml', 'snake_10.yaml', 'three_link_swimmer.yaml'])
def test_config_outputs_match_core(node_process, remote, config):
    process = node_process('--ros-args', '--params-file', config_path(config))
    r = remote(process, read_config(config))
    rng = np.random.default_rng(len(config))
    r.check(rng)
    assert process.interrupt() == 0, process.output()
    assert_no_traceback(process)


def test_namespace(node_process, remote):
    config = 'three_link_swimmer.yaml'
    process = node_process('--ros-args', '--params-file', config_path(config),
                           '-r', '__ns:=/robot')
    r = remote(process, read_config(config), namespace='/robot')
    r.check(np.random.default_rng(7))
    graph = r.probe.node
    assert graph.count_subscribers('/joint_states') == 0
    assert graph.count_publishers('/link_twists/link2') == 0


def test_remap_joint_states(node_process, remote):
    config = 'rp_arm.yaml'
    process = node_process('--ros-args', '--params-file', config_path(config),
                           '-r', 'joint_states:=/js')
    r = remote(process, read_config(config), joint_topic='/js')
    r.check(np.random.default_rng(8))
    assert r.probe.node.count_subscribers('/joint_states') == 0


def test_parameter_overrides_on_command_line(node_process, remote):
    config = 'three_link_swimmer.yaml'
    params = dict(read_config(config), **{'frame_prefix': 'swimmer/',
                                          'chain.link_lengths': [0.5, 1.0, 1.5],
                                          'twist.input_frame': 'body'})
    process = node_process('--ros-args', '--params-file', config_path(config),
                           '-p', 'frame_prefix:=swimmer/',
                           '-p', 'chain.link_lengths:=[0.5, 1.0, 1.5]',
                           '-p', 'twist.input_frame:=body')
    r = remote(process, params)
    r.check(np.random.default_rng(9))


INVALID_FILES = {
    # name: (parameter changes (None removes), the parameter the log line must name)
    'base_enum': ({'chain.base': 'floating'}, 'chain.base'),
    'body_type_enum': ({'body_frame.type': 'tip'}, 'body_frame.type'),
    'input_frame_enum': ({'twist.input_frame': 'world'}, 'twist.input_frame'),
    'body_link_not_in_chain': ({'body_frame.type': 'link', 'body_frame.link': 'link9'},
                               'body_frame.link'),
    'length_nan': ({'chain.link_lengths': [1.0, float('nan'), 1.0]}, 'chain.link_lengths'),
    'length_negative': ({'chain.link_lengths': [1.0, -1.0, 1.0]}, 'chain.link_lengths'),
    'timeout_inf': ({'twist.timeout': float('inf')}, 'twist.timeout'),
    'missing_link_names': ({'chain.link_names': None}, 'chain.link_names'),
    'missing_joint_names': ({'chain.joint_names': None}, 'chain.joint_names'),
    'joint_count': ({'chain.joint_names': ['alpha1']}, 'chain.joint_names'),
    'frames_enum': ({'publish.frames': ['medial', 'tip']}, 'publish.frames'),
    'lengths_scalar': ({'chain.link_lengths': 1.0}, 'chain.link_lengths'),
    'link_name_not_a_topic': ({'chain.link_names': ['link-1', 'link-2', 'link-3']},
                              'chain.link_names'),
}


def assert_clean_failure(process, parameter):
    """Assert a non-zero exit, one error line naming the parameter, no traceback."""
    code = process.wait(EXIT_TIMEOUT)
    text = process.output()
    assert code != 0, text
    assert 'Traceback' not in text, text
    errors = [line for line in text.splitlines()
              if '[FATAL]' in line or '[ERROR]' in line]
    assert len(errors) == 1, text
    assert parameter in errors[0], text


@pytest.mark.parametrize('case', sorted(INVALID_FILES))
def test_invalid_params_file_fails_cleanly(node_process, tmp_path, case):
    changes, parameter = INVALID_FILES[case]
    params = {k: v for k, v in dict(THREE_LINK, **changes).items() if v is not None}
    path = write_params(tmp_path / 'params.yaml', params)
    process = node_process('--ros-args', '--params-file', path)
    assert_clean_failure(process, parameter)


@pytest.mark.parametrize('override, parameter', [
    ('body_frame.offset:=[0.0, .nan, 0.0]', 'body_frame.offset'),
    ('chain.link_masses:=[1.0, -2.0]', 'chain.link_masses'),
    ('chain.joint_types:=[revolute, hinge]', 'chain.joint_types'),
], ids=['offset_nan', 'mass_negative', 'joint_type_enum'])
def test_invalid_override_fails_cleanly(node_process, override, parameter):
    process = node_process('--ros-args', '--params-file', config_path('rp_arm.yaml'),
                           '-p', override)
    assert_clean_failure(process, parameter)


def test_sigint_while_idle_exits_zero(node_process, remote):
    process = node_process('--ros-args', '--params-file', config_path('rp_arm.yaml'))
    remote(process, read_config('rp_arm.yaml'))
    assert process.interrupt() == 0, process.output()
    assert_no_traceback(process)


def set_parameters_client(remote_):
    """Return a SetParameters client on /planar_kinematics/set_parameters, ready."""
    client = remote_.probe.node.create_client(SetParameters, '/planar_kinematics/set_parameters')
    assert remote_.graph.spin_until(client.service_is_ready, DISCOVERY_TIMEOUT), \
        'no /planar_kinematics/set_parameters service'
    return client


def call_set_parameters(remote_, client, parameters, timeout=10.0):
    """Call the service; return the results, or None when there is no answer."""
    request = SetParameters.Request()
    request.parameters = [p if isinstance(p, ParameterMsg) else p.to_parameter_msg()
                          for p in parameters]
    future = client.call_async(request)
    remote_.graph.spin_until(lambda: future.done() or not remote_.process.alive(), timeout)
    if not future.done():
        client.remove_pending_request(future)
        return None
    return future.result().results


def test_set_parameters_service(node_process, remote):
    config = 'three_link_swimmer.yaml'
    process = node_process('--ros-args', '--params-file', config_path(config))
    r = remote(process, read_config(config))
    client = set_parameters_client(r)
    results = call_set_parameters(r, client, [Parameter('chain.link_lengths',
                                                        value=[1.0, 2.0])])
    assert results is not None, f'no answer:\n{process.output()}'
    assert [x.successful for x in results] == [False]
    assert 'chain.link_lengths' in results[0].reason, results[0].reason
    results = call_set_parameters(r, client, [Parameter('body_frame.type', value='tip')])
    assert [x.successful for x in results] == [False]
    assert 'body_frame.type' in results[0].reason, results[0].reason
    r.check(np.random.default_rng(11))
    # An accepted change reaches the next answer.
    results = call_set_parameters(r, client, [Parameter('chain.link_lengths',
                                                        value=[0.5, 1.0, 2.0])])
    assert [x.successful for x in results] == [True], results
    r.model = model(dict(read_config(config), **{'chain.link_lengths': [0.5, 1.0, 2.0]}))
    r.check(np.random.default_rng(12))


def test_set_parameters_service_wrong_type_is_rejected(node_process, remote):
    config = 'three_link_swimmer.yaml'
    process = node_process('--ros-args', '--params-file', config_path(config))
    r = remote(process, read_config(config))
    client = set_parameters_client(r)
    results = call_set_parameters(r, client, [Parameter('chain.link_lengths', value=1.0)])
    assert process.alive(), f'the node died:\n{process.output()}'
    assert results is not None, f'no answer:\n{process.output()}'
    assert [x.successful for x in results] == [False]
    assert 'chain.link_lengths' in results[0].reason, results[0].reason
    r.check(np.random.default_rng(13))

"""
Errors a careless user makes, and the edges of the parameter handling.

Each start-up user error must end ``kinematics_node`` with status 1 and one
line naming the problem and the fix, and the offline tools must give the same
verdict on the same file.  The expected messages are written here from the
issue's wording, not taken from the code.
"""

import os
import re
import select
import signal
import subprocess
import sys
import time

import numpy as np
from planar_kinematics.core.body_frame import body_velocities
from planar_kinematics.pipeline.config.parameters import build_config, config_from_file
from planar_kinematics.pipeline.config.params_file import load_params_file
from planar_kinematics.pipeline.config.ros_args import ros_arguments
from planar_kinematics.pipeline.config.schema import PARAMETERS, ParameterSpec
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED, WAITING
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rclpy.parameter import Parameter
from rclpy.qos import QoSReliabilityPolicy
from support.chains import THREE_LINK
from support.harness import NODE_NAME, stamp_msg
from support.model import CONFIG_DIR, read_config, write_params
from support.tools import BIN, REPO, ros_env, run_tool

SWIMMER = os.path.join(CONFIG_DIR, 'three_link_swimmer.yaml')
EXIT_TIMEOUT = 20.0


def run_node(*args, timeout=EXIT_TIMEOUT):
    """Run kinematics_node to its exit; return CompletedProcess."""
    return run_tool('kinematics_node', *args, timeout=timeout)


def node_error(result):
    """Assert status 1 and exactly one line of output (the fatal one); return its message."""
    text = result.stdout + result.stderr
    assert result.returncode == 1, text
    assert 'Traceback' not in text, text
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text
    assert '[FATAL]' in lines[0] and f'[{NODE_NAME}]' in lines[0], text
    return lines[0].split(f'[{NODE_NAME}]: ', 1)[1]


def tool_error(result, prog='planar_kinematics_bag'):
    """Assert a tool's status 1 and its one error line; return the message."""
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 1, result.stdout + result.stderr
    assert 'Traceback' not in result.stderr, result.stderr
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f'{prog}: error: '), lines[0]
    return lines[0][len(f'{prog}: error: '):]


def write_text(path, text):
    """Write a file that no params file writer would write; return its path as a string."""
    path.write_text(text, encoding='utf-8')
    return str(path)


def swimmer_file(path, key='/**', **changes):
    """Write config/three_link_swimmer.yaml's parameters, with changes, keyed ``key``."""
    params = read_config('three_link_swimmer.yaml')
    for name, value in changes.items():
        if value is None:
            del params[name]
        else:
            params[name] = value
    return write_params(path, params, key=key)


# -- 8, 10: files the node cannot use: one line, status 1, the tools agree --------------

def bad_files(tmp_path):
    """Return case -> (path, words the one line must hold)."""
    return {
        'missing': (str(tmp_path / 'no_such.yaml'), ['no_such.yaml', 'cannot read']),
        # Hand-written: an unclosed list and a file without ros__parameters are the point.
        'invalid_yaml': (write_text(tmp_path / 'invalid.yaml',
                                    '/**:\n  ros__parameters:\n    chain: [1, 2\n'),
                         ['invalid.yaml', 'invalid YAML', 'line']),
        'mixed_list': (swimmer_file(tmp_path / 'mixed.yaml', **{
            'chain.link_lengths': [1, 1.5, 1]}),
            ['chain.link_lengths', 'write 1.0 for 1',
             'rcl needs all elements of a list to have one type']),
        'executable_key': (swimmer_file(tmp_path / 'exe.yaml', 'kinematics_node'),
                           ['kinematics_node', 'named planar_kinematics']),
        'other_node_key': (swimmer_file(tmp_path / 'other.yaml', 'my_robot'),
                           ['my_robot', 'named planar_kinematics']),
        'directory': (str(tmp_path), [str(tmp_path), 'cannot read']),
        'no_ros_parameters': (write_text(tmp_path / 'flat.yaml',
                                         '/**:\n  chain:\n    link_names: [a]\n'),
                              ['flat.yaml', 'ros__parameters']),
    }


@pytest.mark.ros
@pytest.mark.parametrize('case', ['missing', 'invalid_yaml', 'mixed_list', 'executable_key',
                                  'other_node_key', 'directory', 'no_ros_parameters'])
def test_unusable_params_file_one_line_status_one_same_verdict_as_tools(tmp_path, case):
    path, words = bad_files(tmp_path)[case]
    message = node_error(run_node('--ros-args', '--params-file', path))
    for word in words:
        assert word in message, message
    assert '[rcl]' not in message
    tool = tool_error(run_tool('planar_kinematics_bag', '--params', path,
                               tmp_path / 'in_bag', tmp_path / 'out_bag'))
    assert tool == message
    plot = tool_error(run_tool('planar_kinematics_plot', '--params', path, '--bag',
                               tmp_path / 'in_bag', '--output', tmp_path / 'x.png'),
                      'planar_kinematics_plot')
    assert plot == message


def test_integer_lists_and_numbers_are_accepted_by_the_tools(tmp_path):
    path = swimmer_file(tmp_path / 'ints.yaml',
                        **{'chain.link_lengths': [1, 2, 1], 'twist.timeout': 2})
    config = config_from_file(path)
    np.testing.assert_array_equal(config.chain.link_lengths, [1.0, 2.0, 1.0])
    assert config.twist.timeout == 2.0
    config = build_config(dict(THREE_LINK, **{'chain.base_pose': [0, 1, 0],
                                              'chain.base': 'fixed',
                                              'chain.joint_names': ['a', 'b', 'c']}))
    np.testing.assert_array_equal(config.chain.base_pose, [0.0, 1.0, 0.0])


@pytest.mark.ros
@pytest.mark.parametrize('args, words', [
    (['--ros-args', '--log-level', 'bogus'], ['log level']),
    (['--ros-args', '--no-such-option'], ['unknown ROS arguments', '--no-such-option']),
], ids=['log_level', 'unknown_ros_argument'])
def test_other_rcl_refusals_are_one_line_too(args, words):
    message = node_error(run_node(*args))
    for word in words:
        assert word in message, message


def test_mixed_list_refused_by_the_tools_as_by_rcl(tmp_path):
    path = swimmer_file(tmp_path / 'mixed.yaml', **{'body_frame.offset': [0, 0.5, 0]})
    with pytest.raises(ValueError, match=r'body_frame\.offset = \[0, 0\.5, 0\]: write 0\.0 '
                                         r'for 0: rcl needs all elements'):
        config_from_file(path)


@pytest.mark.ros
def test_mixed_list_on_the_command_line_is_one_line(tmp_path):
    message = node_error(run_node('--ros-args', '--params-file', SWIMMER, '-p',
                                  'chain.link_lengths:=[1, 1.5, 1]'))
    assert 'chain.link_lengths' in message and 'write 1.0 for 1' in message


def test_no_section_names_the_keys_found_and_the_node(tmp_path):
    path = swimmer_file(tmp_path / 'exe.yaml', 'kinematics_node')
    with pytest.raises(ValueError) as raised:
        load_params_file(path)
    message = str(raised.value)
    assert 'kinematics_node' in message and 'planar_kinematics' in message
    assert 'chain.link_names' not in message


@pytest.mark.parametrize('key', ['/**', 'planar_kinematics', '/planar_kinematics', '/*',
                                 '/**/planar_kinematics'])
def test_keys_that_apply_to_the_node(tmp_path, key):
    path = swimmer_file(tmp_path / 'p.yaml', key)
    assert load_params_file(path)['chain.link_names'] == ['link1', 'link2', 'link3']


@pytest.mark.parametrize('key', ['robot/planar_kinematics', '/*/planar_kinematics',
                                 'planar_kinematics_2'])
def test_keys_that_do_not_apply_to_the_node(tmp_path, key):
    path = swimmer_file(tmp_path / 'p.yaml', key)
    with pytest.raises(ValueError, match='no section applies'):
        load_params_file(path)


def test_ros_arguments_are_read_like_rcl():
    found = ros_arguments(['exe', 'x', '--ros-args', '--params-file', 'a.yaml', '-p',
                           'twist.timeout:=1', '-r', '__ns:=/robot', '--', '--params-file',
                           'not_ros.yaml', '--ros-args', '--remap', '__node:=other'])
    assert found.params_files == ['a.yaml']
    assert found.parameters == [('twist.timeout', '1')]
    assert (found.namespace, found.node_name) == ('/robot', 'other')


@pytest.mark.ros
def test_no_section_for_a_namespaced_node_names_its_full_name(tmp_path):
    path = swimmer_file(tmp_path / 'p.yaml', '/other_ns/planar_kinematics')
    message = node_error(run_node('--ros-args', '--params-file', path, '-r', '__ns:=/robot'))
    assert '/robot/planar_kinematics' in message and '/other_ns/planar_kinematics' in message


# -- 9: misspelt parameters --------------------------------------------------------------

def test_unknown_parameters_warned_by_the_tools_with_the_closest_name(tmp_path):
    path = swimmer_file(tmp_path / 'typo.yaml', **{
        'twist.timeout': None, 'twist.timout': 1.5, 'chain.link_lenghts': [1.0, 1.0, 1.0]})
    warnings = []
    config = config_from_file(path, warn=warnings.append)
    assert config.twist.timeout == 0.5   # the misspelt one is ignored
    assert len(warnings) == 2, warnings
    assert any('twist.timout' in w and 'twist.timeout' in w for w in warnings), warnings
    assert any('chain.link_lenghts' in w and 'chain.link_lengths' in w for w in warnings)


@pytest.mark.ros
def test_unknown_parameter_warned_by_node_and_tool_alike(tmp_path):
    path = swimmer_file(tmp_path / 'typo.yaml', **{'twist.timeout': None, 'twist.timout': 1.5})
    env_args = ['--ros-args', '--params-file', path]
    process = subprocess.Popen([str(BIN / 'kinematics_node'), *env_args], cwd=REPO,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               env=ros_env(), stdin=subprocess.DEVNULL)
    lines = []
    try:
        # Read until the warning, the node's exit or a deadline (never block for good).
        deadline = time.monotonic() + EXIT_TIMEOUT
        while time.monotonic() < deadline and not any('timout' in x for x in lines):
            ready, _, _ = select.select([process.stdout], [], [], 0.2)
            if ready:
                line = process.stdout.readline()
                if not line:
                    break
                lines.append(line)
            elif any('link twists' in x for x in lines) and time.monotonic() > deadline - 15:
                break   # started 5 s ago and said nothing of the misspelt name
    finally:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=EXIT_TIMEOUT)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    warning = [line for line in lines if 'timout' in line]
    assert len(warning) == 1 and '[WARN]' in warning[0], ''.join(lines)
    node_text = warning[0].split(f'[{NODE_NAME}]: ', 1)[1].strip()
    assert 'did you mean twist.timeout?' in node_text
    tool = run_tool('planar_kinematics_bag', '--params', path, tmp_path / 'missing_bag',
                    tmp_path / 'out')
    assert f'warning: {node_text}' in tool.stderr.splitlines(), tool.stderr


@pytest.mark.ros
@pytest.mark.parametrize('override, words', [
    # rclpy's own failures were a RuntimeError, an RCLError and a type error, with tracebacks.
    ('qos_overrides./joint_states.subscription.reliability:=bogus', ['reliable', 'best_effort']),
    ('qos_overrides./body_twist.subscription.history:=keep_most', ['keep_last', 'keep_all']),
    ('qos_overrides./joint_states.subscription.depth:=-1', ['whole number', '0 to']),
    ('qos_overrides./joint_states.subscription.depth:=deep', ['whole number']),
])
def test_a_qos_override_rclpy_cannot_take_is_one_fatal_line(override, words):
    # body_twist's subscription is made later (twist.source topic after connection, say):
    # its override is checked at start-up all the same.
    message = node_error(run_node('--ros-args', '--params-file', SWIMMER, '-p', override))
    name, value = override.split(':=')
    assert message.startswith(f'invalid parameters: {name} = '), message
    assert value in message and all(word in message for word in words), message


def test_qos_override_parameters_are_not_unknown_to_the_tools(tmp_path):
    path = swimmer_file(tmp_path / 'qos.yaml', **{
        'qos_overrides./joint_states.subscription.reliability': 'reliable'})
    warnings = []
    config_from_file(path, warn=warnings.append)
    assert warnings == []


# -- 11, 12: the first error, and why it waits ----------------------------------------

def test_dash_in_link_name_is_the_error_reported():
    values = dict(THREE_LINK, **{'chain.link_names': ['link-1', 'link-2', 'link-3'],
                                 'chain.base_link': 'link2'})
    with pytest.raises(ValueError) as raised:
        build_config(values)
    message = str(raised.value)
    assert message.startswith("chain.link_names[0] = 'link-1'"), message
    assert 'base_link' not in message


def test_waiting_for_rates_says_a_second_stamped_message_is_needed():
    pipeline = Pipeline(build_config(dict(THREE_LINK, **{'twist.assume_zero': True})))
    update = pipeline.joint_state(10.0, ['alpha1', 'alpha2'], [0.1, 0.2], [])
    assert update.outcome == WAITING
    assert 'second stamped' in update.reason and 'estimate' in update.reason, update.reason
    update = pipeline.joint_state(10.5, ['alpha1', 'alpha2'], [0.2, 0.4], [])
    assert update.outcome == PUBLISHED
    # A joint never seen at all: no word of rates.
    pipeline = Pipeline(build_config(dict(THREE_LINK, **{'twist.assume_zero': True})))
    update = pipeline.joint_state(10.0, ['alpha1'], [0.1], [])
    assert update.outcome == WAITING and 'second stamped' not in update.reason


# -- start-up status and a computation error ---------------------------------------------

@pytest.mark.ros
def test_invalid_parameter_exits_one():
    result = run_node('--ros-args', '--params-file', SWIMMER, '-p', 'twist.timeout:=-1.0')
    assert 'twist.timeout' in node_error(result)


@pytest.mark.ros
def test_computation_error_is_not_reported_as_a_parameter_error():
    # A node whose callback raises ValueError: a bug, not "invalid parameters".
    code = (
        'import sys\n'
        'from rclpy.node import Node\n'
        'from planar_kinematics.ros.runtime import run\n'
        'class Broken(Node):\n'
        '    def __init__(self):\n'
        '        super().__init__("broken")\n'
        '        self.create_timer(0.01, self.tick)\n'
        '    def tick(self):\n'
        '        raise ValueError("math domain error")\n'
        'sys.exit(run(Broken, "broken", ["broken"]))\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=EXIT_TIMEOUT, env=ros_env(), stdin=subprocess.DEVNULL)
    text = result.stdout + result.stderr
    assert result.returncode == 1, text
    assert 'invalid parameters' not in text, text
    assert 'math domain error' in text and 'internal error' in text, text


# -- 14 and the declarations: types, descriptions, QoS overrides ------------------------

@pytest.mark.ros
def test_derived_defaults_are_typed_not_unset(graph_of):
    node = graph_of(THREE_LINK).node
    expected = {'chain.link_masses': Parameter.Type.DOUBLE_ARRAY,
                'chain.joint_types': Parameter.Type.STRING_ARRAY,
                'chain.base_link': Parameter.Type.STRING}
    for name, kind in expected.items():
        assert node.get_parameter(name).type_ == kind, name
        (descriptor,) = node.describe_parameters([name])
        assert descriptor.type == kind.value, name
    for name in PARAMETERS:
        assert node.get_parameter(name).type_ != Parameter.Type.NOT_SET, name


@pytest.mark.ros
def test_an_empty_list_in_a_params_file_is_an_empty_list_of_the_parameter_s_type(graph_of):
    # rcl reads `chain.link_masses: []` in a params file as NOT_SET (a node once died of it).
    params = dict(THREE_LINK, **{'chain.link_masses': None, 'publish.frames': None})
    node = graph_of(params, model=False).node
    assert node.get_parameter('chain.link_masses').type_ == Parameter.Type.DOUBLE_ARRAY
    assert list(node.get_parameter('chain.link_masses').value) == []   # the lengths
    assert node.get_parameter('publish.frames').type_ == Parameter.Type.STRING_ARRAY
    assert list(node.get_parameter('publish.frames').value) == []


@pytest.mark.ros
def test_an_empty_list_for_a_number_is_named(ros_context):
    with pytest.raises(ValueError, match='twist.timeout'):
        KinematicsNode(context=ros_context, parameter_overrides=[
            Parameter(name, value=value) for name, value in THREE_LINK.items()]
            + [Parameter('twist.timeout')])


@pytest.mark.ros
def test_integer_for_a_double_keeps_the_parameter_double(graph_of):
    node = graph_of(dict(THREE_LINK, **{'twist.timeout': 2})).node
    assert node.get_parameter('twist.timeout').type_ == Parameter.Type.DOUBLE
    assert node.get_parameter('twist.timeout').value == 2.0
    (result,) = node.set_parameters([Parameter('twist.timeout', value=3)])
    assert result.successful, result.reason
    value = node.get_parameter('twist.timeout')
    assert value.type_ == Parameter.Type.DOUBLE and value.value == 3.0
    (result,) = node.set_parameters([Parameter('twist.timeout', value=0.25)])
    assert result.successful, result.reason
    assert node.get_parameter('twist.timeout').value == 0.25
    (result,) = node.set_parameters([Parameter('chain.link_masses', value=[1, 2, 3])])
    assert result.successful, result.reason
    assert node.get_parameter('chain.link_masses').type_ == Parameter.Type.DOUBLE_ARRAY


@pytest.mark.ros
def test_empty_list_restores_a_derived_default_and_keeps_the_type(graph_of):
    # With a zero body twist, body_frame/twist is com_mean's velocity from the shape alone,
    # weighed by the link masses in use: the outputs tell which masses those are.
    params = dict(THREE_LINK, **{'chain.link_lengths': [1.0, 2.0, 0.5],
                                 'twist.assume_zero': True})
    graph = graph_of(params)
    r, r_dot, xi = [0.6, -0.9], [0.8, 0.5], [0.0, 0.0, 0.0]
    (result,) = graph.set_parameters({'chain.link_masses': [3.0, 1.0, 1.0]})
    assert result.successful, result.reason
    graph.use(dict(params, **{'chain.link_masses': [3.0, 1.0, 1.0]}))
    graph.step(r, r_dot, 1.0, xi)
    # [] as rclpy types it (a byte array): stored as an empty double array.
    (result,) = graph.set_parameters({'chain.link_masses': []})
    assert result.successful, result.reason
    assert graph.node.get_parameter('chain.link_masses').type_ == Parameter.Type.DOUBLE_ARRAY
    # The derived default: the masses are the lengths again.
    graph.use(dict(params, **{'chain.link_masses': [1.0, 2.0, 0.5]}))
    graph.step(r, r_dot, 2.0, xi)


@pytest.mark.ros
def test_parameter_descriptions_are_declared(graph_of):
    node = graph_of(THREE_LINK).node
    descriptors = node.describe_parameters(list(PARAMETERS))
    for name, descriptor in zip(PARAMETERS, descriptors):
        assert descriptor.description.strip(), name
        assert descriptor.description == PARAMETERS[name].text, name
        assert descriptor.description.startswith(PARAMETERS[name].type_text + ': '), name
        assert descriptor.additional_constraints == PARAMETERS[name].constraints, name


def test_every_parameter_type_matches_its_default():
    python = {'bool': bool, 'double': float, 'integer': int, 'string': str}
    for name, spec in PARAMETERS.items():
        assert len(spec.description) > 10, name
        if spec.default is None:
            assert spec.kind.endswith('[]'), name
        elif spec.kind.endswith('[]'):
            assert isinstance(spec.default, list), name
            assert all(isinstance(v, python[spec.kind[:-2]]) for v in spec.default), name
            assert spec.size is None or len(spec.default) == spec.size, name
        else:
            assert type(spec.default) is python[spec.kind], name


def test_the_type_is_a_field_not_read_from_the_description():
    spec = ParameterSpec('double[3]', [0.0, 0.0, 0.0], 'string: the words say otherwise')
    assert (spec.kind, spec.size) == ('double[]', 3)
    assert spec.text == 'double[3]: string: the words say otherwise'
    assert ParameterSpec('integer', 3, 'double, a misleading text').kind == 'integer'
    with pytest.raises(ValueError, match="parameter type 'float'"):
        ParameterSpec('float', 1.0, 'not a ROS type')


@pytest.mark.ros
def test_qos_override_parameter_takes_effect(graph_of):
    graph = graph_of(dict(THREE_LINK, **{
        'qos_overrides./joint_states.subscription.reliability': 'reliable',
        'qos_overrides./body_twist.subscription.depth': 3}))
    # One subscription each (the ROS graph's): the override made that one reliable, no other.
    (joints,) = graph.endpoints('joint_states', publishers=False)
    (twist,) = graph.endpoints('body_twist', publishers=False)
    assert joints.qos_profile.reliability == QoSReliabilityPolicy.RELIABLE
    assert twist.qos_profile.reliability == QoSReliabilityPolicy.BEST_EFFORT
    # Depth is not in the discovery data: the subscription's own profile (rclpy's) has it.
    (subscription,) = [s for s in graph.node.subscriptions if s.topic_name == '/body_twist']
    assert subscription.qos_profile.depth == 3


@pytest.mark.ros
def test_integer_lists_are_accepted_where_doubles_are_expected(graph_of):
    params = dict(THREE_LINK, **{'chain.link_lengths': [1, 2, 1], 'chain.link_masses': [2, 1, 1],
                                 'body_frame.offset': [0, 1, 0], 'twist.assume_zero': True})
    graph = graph_of(params)
    assert graph.node.get_parameter('chain.link_lengths').value == [1.0, 2.0, 1.0]
    # The chain in use: the outputs are those of the same chain written in doubles.
    graph.use(dict(params, **{'chain.link_lengths': [1.0, 2.0, 1.0],
                              'chain.link_masses': [2.0, 1.0, 1.0],
                              'body_frame.offset': [0.0, 1.0, 0.0]}))
    graph.step([0.4, -0.3], [0.7, -0.2], 1.0, [0.0, 0.0, 0.0])


# -- the zero-stamp fallback: the node's clock is the time of the message ---------------

@pytest.mark.ros
def test_zero_stamp_takes_the_clock_for_rates_and_twist_timeout(graph_of):
    params = dict(THREE_LINK, **{'publish.frames': ['medial'], 'twist.timeout': 0.5})
    graph = graph_of(params, sim_time=True)
    m = graph.model
    xi = [0.1, 0.2, -0.3]
    graph.set_clock(100.0)
    graph.twist(xi, 0.0)
    graph.joints([0.1, 0.2], stamp=0.0)
    # Taken at 100.0 (before the clock moves on): /diagnostics counts it.
    graph.wait_diagnostics(lambda values: values['joint_states received'] == '1')
    graph.set_clock(100.25)
    graph.joints([0.2, 0.0], stamp=0.0)
    got = graph.wait(stamp_msg(100.25), timeout=3.0)
    assert len(got) == len(m.topics()), 'no answer at the clock time'
    # Rates from the clock times: (0.2 - 0.1) / 0.25 and (0.0 - 0.2) / 0.25.
    r_dot = np.array([0.4, -0.8])
    _, xi_beta = body_velocities(m.body_frame, np.array([0.2, 0.0]), r_dot, np.array(xi))
    beta = got['body_frame/twist'].twist
    np.testing.assert_allclose([beta.linear.x, beta.linear.y, beta.angular.z],
                               xi_beta, atol=1e-9)
    # The twist was taken at 100.0: at 100.75 it is older than twist.timeout.
    graph.set_clock(100.75)
    graph.joints([0.3, 0.0], stamp=0.0)
    assert not graph.wait(stamp_msg(100.75), timeout=3.0), \
        'a twist older than twist.timeout (by clock) was used'


# -- body_frame.point ---------------------------------------------------------------------

def test_default_body_frame_point_is_medial():
    pipeline = Pipeline(build_config(dict(THREE_LINK, **{
        'body_frame.type': 'link', 'body_frame.link': 'link3', 'twist.assume_zero': True,
        'publish.frames': ['proximal', 'medial', 'distal']})))
    update = pipeline.joint_state(1.0, ['alpha1', 'alpha2'], [0.3, -0.7], [0.5, 0.25])
    assert update.outcome == PUBLISHED
    # beta is link3's medial frame: its body velocity is that frame's.
    np.testing.assert_allclose(update.beta, update.links.g[2], atol=1e-12)
    assert not np.allclose(update.beta, update.links.h[2])


def test_setup_py_gives_no_tests_require_warning():
    source = (REPO / 'setup.py').read_text(encoding='utf-8')
    assert 'tests_require=' not in source
    result = subprocess.run([sys.executable, '-W', 'default', 'setup.py', '--name'], cwd=REPO,
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert 'tests_require' not in result.stderr and 'Warning' not in result.stderr, \
        result.stderr


# -- hypothesis: a thorough profile with a fresh seed -----------------------------------

PROPERTY_SCRIPT = """
import os

import conftest  # noqa: F401 loads the profile, as for the suite
from hypothesis import given, strategies as st
from support.strategies import PROPERTY_SETTINGS


@PROPERTY_SETTINGS
@given(st.integers(0, 10 ** 12))
def test_draws(x):
    with open(os.environ['DRAWN'], 'a') as stream:
        stream.write(f'{x}\\n')


@PROPERTY_SETTINGS
@given(st.integers(0, 10 ** 12))
def test_fails(x):
    assert x < 10 ** 11
"""


def _run_properties(tmp_path, profile, run):
    script = tmp_path / 'test_profile_probe.py'
    script.write_text(PROPERTY_SCRIPT, encoding='utf-8')
    drawn = tmp_path / f'drawn_{profile}_{run}.txt'
    env = dict(ros_env(), PLANAR_KINEMATICS_HYPOTHESIS=profile,
               PLANAR_KINEMATICS_HYPOTHESIS_EXAMPLES='120', DRAWN=str(drawn))
    result = subprocess.run(
        [sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', '--rootdir',
         str(tmp_path), '-c', os.devnull, '--import-mode=append', str(script)],
        capture_output=True, text=True, timeout=120, env=env,
        cwd=str(REPO / 'test'))
    values = drawn.read_text(encoding='utf-8').split()
    return result, values


def test_thorough_profile_has_more_examples_a_fresh_seed_and_a_reproducer(tmp_path):
    (fast1, drawn_fast1), (fast2, drawn_fast2) = (
        _run_properties(tmp_path, 'fast', k) for k in (1, 2))
    assert len(drawn_fast1) == 50 and drawn_fast1 == drawn_fast2   # fixed and fast
    (thorough1, drawn1), (thorough2, drawn2) = (
        _run_properties(tmp_path, 'thorough', k) for k in (1, 2))
    assert len(drawn1) == len(drawn2) == 120
    assert drawn1 != drawn2, 'the thorough profile drew the same examples twice'
    for result in (thorough1, thorough2):
        assert result.returncode == 1, result.stdout + result.stderr
        assert '@reproduce_failure' in result.stdout, result.stdout


@pytest.mark.parametrize('name, value', [
    ('body_frame.offset', [1e308, 0.0, 0.0]),
    ('chain.link_lengths', [1.0, 1e200, 1.0]),
    ('joint_states.velocity_variance', [1e300]),
    ('odometry.pose_covariance_diagonal', [0.0, 0.0, 0.0, 0.0, 0.0, 1e308]),
    ('twist.timeout', 1e150),
])
def test_finite_but_huge_parameter_values_are_refused_naming_them(name, value):
    # Accepted before, they made every update overflow and be dropped (or the plot
    # tool end on NaN axis limits); refused like the inputs beyond 1e100.
    params = dict(THREE_LINK, **{name: value})
    with pytest.raises(ValueError, match=re.escape(name) + r'(\[\d\])? = .*beyond'):
        build_config(params)

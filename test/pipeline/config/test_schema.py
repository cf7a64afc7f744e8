"""
The one declaration of both nodes' parameters: its validators by name, and what reads it.

Every declared default passes its own validators; each validator (gt, ge, le, choices,
size, required, distinct, or_list) refuses what it names in one line that starts with
the parameter's name; build_config and the gait driver's readers refuse through it.
"""

import dataclasses
import math

from planar_kinematics.pipeline.config.driver_config import driver_options, gait_from_values
from planar_kinematics.pipeline.config.parameters import build_config, Config
from planar_kinematics.pipeline.config.schema import (EVERY_OUTPUT, GAIT_DRIVER_PARAMETERS,
                                                      PARAMETERS, ParameterSpec)
import pytest

THREE = {'chain.link_names': ['link1', 'link2', 'link3'], 'chain.link_lengths': [1.0, 1.0, 1.0],
         'chain.joint_names': ['joint1', 'joint2']}


@pytest.mark.parametrize('declaration', [PARAMETERS, GAIT_DRIVER_PARAMETERS],
                         ids=['kinematics_node', 'gait_driver'])
def test_every_default_passes_its_own_validators(declaration):
    for name, spec in declaration.items():
        if spec.default is None:
            continue
        read = spec.read(name, spec.default)
        if isinstance(spec.default, list):
            assert read == tuple(spec.default), name
        else:
            assert read == spec.default and type(read) is type(spec.default), name


@pytest.mark.parametrize('spec, value, message', [
    (ParameterSpec('double', 1.0, '', gt=0.0), 0.0, 'p = 0.0: must be positive'),
    (ParameterSpec('double', 1.0, '', gt=0.5), 0.5, 'p = 0.5: must be > 0.5'),
    (ParameterSpec('double', 1.0, '', ge=0.0), -1, 'p = -1.0: must be >= 0'),
    (ParameterSpec('double', 1.0, '', gt=0.0, le=1.0), 1.5, 'p = 1.5: must be in (0, 1]'),
    (ParameterSpec('double', 1.0, '', le=10.0), 11.0, 'p = 11.0: must be <= 10'),
    (ParameterSpec('integer', 3, '', ge=3), 2, 'p = 2: must be an integer >= 3'),
    (ParameterSpec('integer', 3, ''), 2.0, 'p = 2.0: expected an integer'),
    (ParameterSpec('double', 1.0, ''), True, 'p = True: expected a number'),
    (ParameterSpec('double', 1.0, ''), math.nan, 'p = nan: must be finite'),
    (ParameterSpec('double', 1.0, ''), 1e300, 'p = 1e+300: beyond +-1e+100'),
    (ParameterSpec('bool', False, ''), 1, 'p = 1: expected true or false'),
    (ParameterSpec('string', 'a', '', choices=('a', 'b')), 'c', "p = 'c': must be one of a, b"),
    (ParameterSpec('string[]', None, '', choices=('a', 'b')), ['a', 'c'],
     "p[1] = 'c': must be one of a, b"),
    (ParameterSpec('string[]', None, '', distinct=True), ['a', 'a'], "p[1] = 'a' is a duplicate"),
    (ParameterSpec('string[]', None, '', distinct=True), ['a', ' '], 'p[1] is empty'),
    (ParameterSpec('string[]', None, 'what it is', required=True), [],
     'p is required (what it is)'),
    (ParameterSpec('string[]', None, ''), 'a', "p = 'a': expected a list"),
    (ParameterSpec('string[]', None, ''), [1], 'p = [1]: expected a list of strings'),
    (ParameterSpec('double[]', None, ''), ['x'], "p = ['x']: expected a list of numbers"),
    (ParameterSpec('double[3]', [0.0] * 3, ''), [1.0, 2.0], 'p has 2 values, expected 3'),
    (ParameterSpec('double[3]', [0.0] * 3, ''), [], 'p has 0 values, expected 3'),
    (ParameterSpec('double[]', None, '', ge=0.0), [0.0, -1.0], 'p[1] = -1.0: must be >= 0'),
    (ParameterSpec('double', 1.0, '', gt=0.0, or_list=True), [1.0, 0.0],
     'p[1] = 0.0: must be positive'),
])
def test_each_validator_refuses_in_one_line_naming_the_parameter(spec, value, message):
    with pytest.raises(ValueError) as error:
        spec.read('p', value)
    assert str(error.value).startswith(message)
    assert '\n' not in str(error.value)


def test_values_are_typed_by_their_declaration():
    assert ParameterSpec('double', 1.0, '').read('p', 2) == 2.0
    assert isinstance(ParameterSpec('double', 1.0, '').read('p', 2), float)
    assert ParameterSpec('double[]', None, '').read('p', [1, 2]) == (1.0, 2.0)
    assert ParameterSpec('double[]', None, '').read('p', []) is None
    assert ParameterSpec('double', 1.0, '', or_list=True).read('p', [1, 2]) == (1.0, 2.0)
    assert ParameterSpec('double', 1.0, '', or_list=True).read('p', 3) == 3.0


def test_constraints_say_the_validators_in_words():
    assert ParameterSpec('double', 1.0, '', gt=0.0, le=1.0).constraints == 'in (0, 1]'
    assert ParameterSpec('double', 1.0, '', ge=0.0).constraints == '>= 0'
    spec = ParameterSpec('string[]', None, '', choices=('a', 'b'), distinct=True, required=True)
    assert spec.constraints == 'one of: a, b, distinct, non-empty, required'


@pytest.mark.parametrize('name, value, message', [
    ('twist.timeout', 0.0, 'twist.timeout = 0.0: must be positive'),
    ('publish.frames', ['medial', 'medial'], "publish.frames[1] = 'medial' is a duplicate"),
    ('publish.representation', 'local', "publish.representation = 'local': must be one of"),
    ('odometry.pose_covariance_diagonal', [0.0] * 5,
     'odometry.pose_covariance_diagonal has 5 values, expected 6'),
    ('joint_states.velocity_variance', [-1.0], 'joint_states.velocity_variance[0] = -1.0: must'),
    ('publish.frames', ['middle'], "publish.frames[0] = 'middle': must be one of proximal,"),
    # rclpy's timer holds its period in int64 ns (at most 9.2e9 s): 1e10 s raised a
    # TypeError from create_timer, at start-up and in the set_parameters callback.
    ('diagnostics.period', 1e10,
     'diagnostics.period = 10000000000.0: must be >= 0.01 and <= 86400'),
])
def test_build_config_refuses_through_the_declaration(name, value, message):
    with pytest.raises(ValueError, match='^' + message.replace('[', r'\[').replace(']', r'\]')
                       .replace('(', r'\(').replace(')', r'\)')):
        build_config({**THREE, name: value})


@pytest.mark.parametrize('values, message', [
    ({'rate': 0.0}, 'rate = 0.0: must be in (0, 1000]'),
    ({'rate': 2000.0}, 'rate = 2000.0: must be in (0, 1000]'),
    ({'wait_for_subscribers': 1.5}, 'wait_for_subscribers = 1.5: expected an integer'),
    ({'chain.base': 'floating'}, "chain.base = 'floating': must be one of mobile, fixed"),
    ({'offset': [0.1, 'x']}, "offset[1] = 'x': expected a number"),
])
def test_the_gait_driver_reads_its_declaration(values, message):
    values = {'joint_names': ['a', 'b'], **values}
    with pytest.raises(ValueError) as error:
        driver_options(values, gait_from_values(values))
    assert str(error.value).startswith(message)


def test_the_driver_reads_the_kinematics_nodes_parameters_as_the_node_declares_them():
    for name in ('twist.source', 'chain.joint_names', 'chain.base'):
        node, driver = PARAMETERS[name], GAIT_DRIVER_PARAMETERS[name]
        assert (driver.type, driver.default, driver.choices) == \
            (node.type, node.default, node.choices), name
        assert not driver.required, name   # the driver runs without the node's params file


def test_every_output_turns_on_each_publish_switch_of_the_viscous_model():
    switches = {name for name, spec in PARAMETERS.items()
                if name.startswith('publish.') and spec.kind == 'bool'}
    off = {name for name in switches if EVERY_OUTPUT.get(name) is not True}
    assert off == {'publish.kinetic_energy'}   # the inertial models' output, not viscous's
    config = build_config({**THREE, **EVERY_OUTPUT})
    assert config.odometry.enabled and config.tf.enabled and config.twist.covariance
    assert tuple(config.publish.frames) == ('proximal', 'medial', 'distal')


def test_the_config_is_sections_of_typed_fields_none_an_object():
    sections = [field.type for field in dataclasses.fields(Config)
                if dataclasses.is_dataclass(field.type)]
    for section in [Config, *sections]:
        for field in dataclasses.fields(section):
            assert field.type not in (object, 'object'), f'{section.__name__}.{field.name}'


def test_each_section_holds_its_parameters_as_declared():
    config = build_config(THREE)
    sections = {'twist': config.twist, 'joint_states': config.joint_states,
                'odometry': config.odometry, 'publish': config.publish, 'tf': config.tf,
                'diagnostics': config.diagnostics}
    for prefix, section in sections.items():
        for field in dataclasses.fields(section):
            name = f'{prefix}.{field.name}'
            if name == 'joint_states.velocity_variance':   # one per joint
                assert getattr(section, field.name) == (0.0, 0.0)
                continue
            spec = PARAMETERS[name]
            assert getattr(section, field.name) == spec.read(name, spec.default), name
    assert config.body_frame.name == 'body' and config.body_frame.frame.kind == 'com_mean'
    assert config.physics.name == 'viscous' and config.physics.connection is None

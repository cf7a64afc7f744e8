"""
Errors per layer: each sub-package's own, under one project base.

A caller catches what it means: a chain's refusal is a ChainError, a physics
model's a ModelError, a configuration's a ConfigError whatever refused it (the
lower layer's error its cause), and ``except ValueError`` still catches each
refusal of a bad value, as it did before they had names.
"""

import ast
import inspect
from pathlib import Path

from planar_kinematics import PlanarKinematicsError
from planar_kinematics.core import errors as core_errors
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import errors as locomotion_errors
from planar_kinematics.locomotion.connection import physics_of
from planar_kinematics.offline import errors as offline_errors
from planar_kinematics.pipeline import errors as pipeline_errors
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.params_file import check_value
from planar_kinematics.pipeline.runtime import update as pl
from planar_kinematics.ros import errors as ros_errors
import pytest

PACKAGE = Path(__file__).resolve().parents[1] / 'planar_kinematics'
LAYERS = {core_errors: core_errors.CoreError, locomotion_errors: locomotion_errors.LocomotionError,
          pipeline_errors: pipeline_errors.PipelineError, ros_errors: ros_errors.RosError,
          offline_errors: offline_errors.OfflineError}
TWO_LINKS = {'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1.0, 0.5],
             'chain.joint_names': ['q']}


def test_each_layer_defines_its_errors_under_the_project_base():
    for module, base in LAYERS.items():
        assert issubclass(base, PlanarKinematicsError)
        defined = [value for value in vars(module).values() if inspect.isclass(value)
                   and issubclass(value, Exception) and value.__module__ == module.__name__]
        assert base in defined
        for error in defined:
            assert issubclass(error, base), error
    for error in (core_errors.ChainError, core_errors.OutsideGrid, core_errors.UndefinedFrame,
                  locomotion_errors.ArgumentError, locomotion_errors.GaitError,
                  locomotion_errors.ModelError, locomotion_errors.SingularShape,
                  pipeline_errors.ConfigError, pipeline_errors.DescriptionError,
                  ros_errors.OptionError, offline_errors.InputError):
        assert issubclass(error, ValueError), error   # as the bare ValueErrors were
    assert not issubclass(pipeline_errors.Rejected, ValueError)   # the per-message path's


def test_no_bare_value_error_in_any_layer():
    raising = set()
    for path in PACKAGE.rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and \
                    getattr(node.exc.func, 'id', None) == 'ValueError':
                raising.add(str(path.relative_to(PACKAGE)))
    assert not raising


def test_the_offline_tools_errors_are_the_packages():
    from planar_kinematics.demo.processes import DemoError
    from planar_kinematics.offline.bags import BagError
    from planar_kinematics.offline.cli import CommandError, UsageError
    from planar_kinematics.offline.corpus import ClusterError
    from planar_kinematics.offline.fit import FitError
    for error in (BagError, FitError, ClusterError, CommandError, UsageError, DemoError):
        assert issubclass(error, offline_errors.OfflineError), error
    assert issubclass(FitError, ValueError)   # as it was


def test_a_chain_refuses_with_a_chain_error():
    with pytest.raises(core_errors.ChainError, match=r'chain.link_lengths\[1\] = -0.5'):
        Chain.from_description(['a', 'b'], [1.0, -0.5], ['q'])
    chain = Chain.from_description(['a', 'b'], [1.0, 0.5], ['q'])
    with pytest.raises(core_errors.ChainError, match="body_frame.type = 'middle'"):
        BodyFrame.from_description(chain, 'middle')


def test_a_physics_model_refuses_with_a_model_error():
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 0.5, 0.5], ['q1', 'q2'])
    with pytest.raises(locomotion_errors.ModelError, match=r"physics.wheels = \['z'\]"):
        physics_of(chain, 'wheeled', wheels=['z'])


def test_a_configuration_is_refused_with_a_config_error_whatever_refused_it():
    with pytest.raises(pipeline_errors.ConfigError, match=r'chain.link_lengths\[1\]') as info:
        build_config(dict(TWO_LINKS, **{'chain.link_lengths': [1.0, -0.5]}))
    assert type(info.value.__cause__) is core_errors.ChainError
    values = dict(TWO_LINKS, **{'chain.link_names': ['a', 'b', 'c'],
                                'chain.link_lengths': [1.0, 0.5, 0.5],
                                'chain.joint_names': ['q1', 'q2'],
                                'physics.model': 'wheeled', 'physics.wheels': ['z']})
    with pytest.raises(pipeline_errors.ConfigError, match='physics.wheels') as info:
        build_config(values)
    assert type(info.value.__cause__) is locomotion_errors.ModelError
    with pytest.raises(pipeline_errors.ConfigError, match='body_frame.offset'):
        build_config(dict(TWO_LINKS, **{'body_frame.offset': [0.0, 1.0]}))
    with pytest.raises(pipeline_errors.ConfigError, match='chain.link_lengths has no value'):
        check_value('chain.link_lengths', None)
    with pytest.raises(ValueError):   # compatibility: callers that catch ValueError
        build_config(dict(TWO_LINKS, **{'chain.link_lengths': [1.0, -0.5]}))


def test_a_bad_robot_description_is_a_description_error():
    values = {'chain.description': 'urdf', 'chain.base': 'fixed'}
    with pytest.raises(pipeline_errors.DescriptionError, match='robot_description'):
        build_config(values, '<robot name="r"><link name="a"/><joint')
    with pytest.raises(pipeline_errors.ConfigError):
        build_config(values, '')


def test_a_rejected_message_carries_its_outcome_reason_and_kind():
    pipeline = pl.Pipeline(build_config(TWO_LINKS))
    rejected = pipeline.body_twist(1.0, (0.0, float('nan'), 0.0))
    assert isinstance(rejected, pipeline_errors.Rejected)
    assert (rejected.outcome, rejected.kind) == (pl.DROPPED, 'twist')
    assert str(rejected) == rejected.reason and 'the previous twist stays in use' in str(rejected)
    assert pipeline.body_twist(1.0, (0.1, 0.0, 0.0)) is None
    update = pipeline.joint_state(1.0, ['q', 'q'], [0.1, 0.2], [])   # never raised out
    assert (update.outcome, update.kind) == (pl.DROPPED, 'duplicates')
    assert update.reason == "duplicate joint names ['q']"

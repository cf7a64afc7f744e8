"""
Property test of the pipeline's physics-model and world outputs under hostile input streams.

The stream strategy of support/fuzz.py (random subsets, unknown and duplicate names,
wrong lengths, NaN, +-inf, 1e308, denormals; zero, negative, repeated, decreasing
and huge stamps, random covariances) interleaved with good messages, through
:class:`~planar_kinematics.pipeline.runtime.update.Pipeline` configured with what test_fuzz.py
leaves out: ``twist.source: connection`` with ``publish.connection`` and
``publish.power``, ``body_frame.type: min_perturbation``, ``chain.description:
urdf`` (a -z joint axis) with ``twist.covariance``, all with TF, odometry and
every other output on.  Asserts: no exception, nothing non-finite in a published
update, every good message answered and equal, in its history-free fields, to a
fresh pipeline fed only that message's state.
"""

from hypothesis import given, HealthCheck, settings
import numpy as np
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
import pytest
from support import fuzz
from support.fuzz import assert_equal_history_free, assert_finite, GOOD_COVARIANCE

URDF = ''.join([
    '<?xml version="1.0"?><robot name="swimmer">',
    *(f'<link name="s/l{i}"><collision><origin xyz="0.25 0 0"/><geometry>'
      '<box size="0.5 0.05 0.05"/></geometry></collision><inertial><mass value="1.5"/>'
      '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>'
      for i in (1, 2, 3)),
    '<joint name="q1" type="continuous"><parent link="s/l1"/><child link="s/l2"/>'
    '<origin xyz="0.5 0 0"/><axis xyz="0 0 -1"/></joint>',
    '<joint name="q2" type="revolute"><parent link="s/l2"/><child link="s/l3"/>'
    '<origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>'
    '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>',
    '</robot>'])
JOINTS = ['q1', 'q2']
SWIMMER = {
    'chain.link_names': ['l1', 'l2', 'l3'], 'chain.link_lengths': [0.5, 0.7, 0.4],
    'chain.joint_names': JOINTS, 'twist.source': 'connection',
    'publish.connection': True, 'publish.power': True, 'odometry.enabled': True,
    'tf.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True,
    'publish.frames': ['proximal', 'medial', 'distal'],
}
CONFIGS = {
    'connection': SWIMMER,
    'connection_world_aligned': dict(SWIMMER, **{'publish.representation': 'world_aligned',
                                                 'physics.drag_ratio': [2.0, 30.0, 2.0]}),
    'min_perturbation': dict(SWIMMER, **{'body_frame.type': 'min_perturbation',
                                         'body_frame.min_perturbation.points': 9,
                                         'body_frame.min_perturbation.range': 1.6}),
    'urdf_covariance': dict(
        {k: v for k, v in SWIMMER.items() if not k.startswith('chain.')},
        **{'chain.description': 'urdf', 'robot_description': URDF, 'twist.source': 'topic',
           'twist.covariance': True, 'joint_states.velocity_variance': [0.01, 0.3],
           'odometry.pose_covariance_diagonal': [0.1] * 6}),
}


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


@pytest.mark.parametrize('name', sorted(CONFIGS))
def test_hostile_streams_through_the_newer_outputs(name, monkeypatch):
    # bad_message draws names from fuzz.NAMES: this chain's joints, unknown, repeated.
    monkeypatch.setattr(fuzz, 'NAMES', JOINTS + ['unknown', 'q1'])
    config = build_config(CONFIGS[name])
    published = [0]

    @settings(max_examples=60, deadline=None, print_blob=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.large_base_example])
    @given(fuzz.stream(joints=2, events_between=(10, 40)))
    def run(events):
        p = pl.Pipeline(config)
        for event in events:
            if event[0] == 'twist':
                p.body_twist(*event[1:])
                continue
            if event[0] == 'joints':
                update = p.joint_state(*event[1:])
            else:
                _, t, r, r_dot, xi = event
                assert p.body_twist(t, xi, GOOD_COVARIANCE) is None
                update = p.joint_state(t, JOINTS, r, r_dot)
                assert update.outcome == pl.PUBLISHED, (update.outcome, update.reason)
                fresh = pl.Pipeline(config)
                fresh.body_twist(t, xi, GOOD_COVARIANCE)
                expected = fresh.joint_state(t, JOINTS, r, r_dot)
                assert_equal_history_free(update, expected, config.publish.representation)
                np.testing.assert_array_equal(update.connection, expected.connection)
                assert update.power == expected.power
            if update.outcome == pl.PUBLISHED:
                published[0] += 1
                assert_finite(tuple(update))
                assert pl.non_finite(update) is None
                if config.publish.connection:
                    assert update.connection.shape == (3, 2)
                    assert (update.power is not None) == config.publish.power
    run()
    assert published[0] > 60


@pytest.mark.parametrize('names', [[], ['gripper']])
@pytest.mark.parametrize('name', ['connection', 'connection_world_aligned'])
def test_a_far_future_joint_state_naming_no_chain_joint_costs_at_most_one_reset(name, names):
    # One bad far-future stamp followed by normal ones costs at most the one
    # reset.  A JointState naming no chain joint (another driver's) used to be published
    # at its stamp: the odometry integrated up to 1e9 s and then skipped every later stamp
    # as "before the last integrated one", so /odom and odom -> beta stopped for good.
    pipeline = pl.Pipeline(build_config(CONFIGS[name]))
    for t in (101.75, 102.0):
        pipeline.joint_state(t, JOINTS, [0.1, 0.2], [0.3, 0.4])
    ignored = pipeline.joint_state(1e9, names, [0.0] * len(names), [])
    assert ignored.outcome == pl.IGNORED and ignored.links is None
    pipeline.joint_state(102.25, JOINTS, [0.1, 0.2], [0.3, 0.4])
    after = pipeline.joint_state(102.5, JOINTS, [0.1, 0.2], [0.3, 0.4])
    assert after.outcome == pl.PUBLISHED and after.world.pose is not None

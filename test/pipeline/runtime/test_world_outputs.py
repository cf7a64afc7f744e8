"""
World-frame outputs of one update against closed forms.

The module: planar_kinematics.pipeline.runtime.world_outputs.

The re-expressed twists and the Jacobians are checked against finite
differences of world poses (reference forward kinematics placed by the
odometry pose), link poses against forward kinematics multiplied out in
reference_kinematics.  Every output is read from the update's KinematicState;
no expected value is computed by the code under test.
"""

import numpy as np
from planar_kinematics.core import world
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import world_outputs
from planar_kinematics.pipeline.runtime.update import Pipeline
import pytest

from support import reference_kinematics as ref
from support.chains import FIXED_RP
from support.world_reference import (assert_pose as _assert_pose, desc as _desc,
                                     fd_jacobians, fd_representations, FD_TOL,
                                     FOUR_PRISMATIC, POINTS, reference_beta as _reference_beta,
                                     THREE_LINK)


# -- WorldOutputs: one update ----------------------------------------------------------

def test_defaults_ask_for_nothing_in_the_world_frame():
    config = build_config(THREE_LINK)
    assert not world_outputs.enabled(config)
    assert (config.odometry.enabled, config.odometry.world_frame, config.publish.link_poses,
            config.publish.markers, config.publish.representation, config.publish.jacobians) == \
        (False, 'odom', False, False, 'body', False)
    update = world_outputs.WorldOutputs(config).update(1.0, _state(
        config, [0.3, -0.4], [0.1, 0.2], [0.1, 0.0, 0.2]))
    assert update.pose is None and update.twists is None and update.jacobians is None
    assert update.links_beta is None and update.links_world is None


def _state(config, r, r_dot, xi):
    """Return the update's KinematicState, as the pipeline builds it."""
    return config.body_frame.frame.state(np.asarray(r, dtype=float).tolist(),
                                         np.asarray(r_dot, dtype=float).tolist(),
                                         np.asarray(xi, dtype=float).tolist(),
                                         config.twist.input_frame)


@pytest.mark.parametrize('kind', ['spatial', 'world_aligned'])
@pytest.mark.parametrize('odometry', [True, False])
@pytest.mark.parametrize('params', [THREE_LINK, FOUR_PRISMATIC])
def test_represented_twists_match_finite_differences_of_world_poses(params, odometry, kind):
    config = build_config(dict(params, **{'odometry.enabled': odometry,
                                          'publish.representation': kind}))
    rng = np.random.default_rng(8)
    outputs = world_outputs.WorldOutputs(config)
    G = np.array([1.5, -0.7, 2.9]) if odometry else np.zeros(3)
    if odometry:
        outputs.odometry = world.Odometry(pose=G)      # away from the identity
    for _ in range(3):
        r = ref.random_joints(rng, config.chain.joint_types)
        r_dot, xi_b = rng.uniform(-1, 1, config.chain.n), rng.uniform(-1, 1, 3)
        state = _state(config, r, r_dot, xi_b)
        update = outputs.update(5.0, state)
        if odometry:
            _assert_pose(update.pose, G, 1e-15)       # the first stamp only starts it
            outputs.odometry = world.Odometry(pose=G)
        else:
            assert update.pose is None
        fd = fd_representations(config, G, r, r_dot, xi_b)
        links, beta = update.twists
        column = 0 if kind == 'spatial' else 1
        for k, point in enumerate(POINTS):
            if point not in config.publish.frames:
                assert links[k] is None
                continue
            for i in range(config.chain.N):
                np.testing.assert_allclose(links[k][i], fd[(point, i)][column], atol=FD_TOL,
                                           err_msg=f'{kind} {point} {i}')
        np.testing.assert_allclose(beta, fd['beta'][column], atol=FD_TOL, err_msg='beta')
        np.testing.assert_array_equal(update.xi_beta, state.beta_twist())


def test_link_poses_in_the_world_are_the_odometry_pose_times_poses_in_beta():
    config = build_config(dict(THREE_LINK, **{'odometry.enabled': True,
                                              'publish.link_poses': True}))
    outputs = world_outputs.WorldOutputs(config)
    xi_b = np.array([0.3, 0.1, 0.9])
    r, r_dot = np.array([0.4, -0.9]), np.zeros(2)
    for t in (1.0, 1.25, 1.75):
        update = outputs.update(t, _state(config, r, r_dot, xi_b))
    # Constant shape: beta moves with constant xi_beta, so G = exp(0.75 xi_beta).
    xi_beta = np.array(_state(config, r, r_dot, xi_b).beta_twist())
    G = ref.expm(ref.hat(0.75 * xi_beta))
    _assert_pose(update.pose, ref.xyt(G), 1e-12)
    f, g, h = ref.chain_frames(_desc(config), r)
    B_inv = ref.inv(_reference_beta(config, r, f, g, h))
    for i in range(3):
        _assert_pose(update.links_beta[i], ref.xyt(B_inv @ g[i]), 1e-12)
        _assert_pose(update.links_world[i], ref.xyt(G @ B_inv @ g[i]), 1e-12)
    assert update.twists is None and update.jacobians is None


def test_a_skipped_stamp_gives_no_world_outputs_but_the_body_frame_ones():
    config = build_config(dict(THREE_LINK, **{
        'odometry.enabled': True, 'publish.link_poses': True,
        'publish.representation': 'spatial'}))
    outputs = world_outputs.WorldOutputs(config)
    r, r_dot, xi_b = np.array([0.4, -0.9]), np.array([0.1, 0.3]), np.array([0.3, 0.1, 0.9])
    state = _state(config, r, r_dot, xi_b)
    assert outputs.update(2.0, state).skipped is None
    update = outputs.update(2.0, state)
    assert 'repeats' in update.skipped
    assert update.pose is None and update.links_world is None and update.twists is None
    assert update.links_beta is not None


def test_a_pipeline_without_world_outputs_computes_none_and_drops_them_when_switched_off():
    # The node's "nothing world-related is computed" (no topic shows it): the pipeline's.
    assert Pipeline(build_config(THREE_LINK)).world is None
    on = Pipeline(build_config(dict(THREE_LINK, **{'odometry.enabled': True})))
    assert on.world is not None and on.world.odometry is not None
    assert Pipeline(build_config(THREE_LINK), previous=on).world is None


def test_world_outputs_keep_the_odometry_across_configs_while_it_stays_on():
    on = build_config(dict(THREE_LINK, **{'odometry.enabled': True}))
    first = world_outputs.WorldOutputs(on)
    first.odometry.pose = np.array([1.0, 2.0, 0.5])
    assert world_outputs.WorldOutputs(on, first).odometry is first.odometry
    markers = build_config(dict(THREE_LINK, **{'publish.markers': True}))
    off = world_outputs.WorldOutputs(markers, first)
    assert off.odometry is None
    again = world_outputs.WorldOutputs(on, off)
    np.testing.assert_array_equal(again.odometry.pose, np.zeros(3))


# -- Jacobians -------------------------------------------------------------------------

@pytest.mark.parametrize('params', [THREE_LINK, FOUR_PRISMATIC, FIXED_RP])
def test_jacobians_match_finite_differences_of_forward_kinematics(params):
    # Every point published, so that every frame's Jacobian is computed and checked.
    config = build_config(dict(params, **{'publish.jacobians': True,
                                          'publish.frames': list(POINTS)}))
    rng = np.random.default_rng(9)
    r = ref.random_joints(rng, config.chain.joint_types)
    state = _state(config, r, np.zeros(config.chain.n), np.zeros(3))
    J_links, J_beta = world_outputs.WorldOutputs(config).update(0.0, state).jacobians
    fd = fd_jacobians(config, r)
    width = config.chain.n_columns
    assert width == (3 + config.chain.n if config.chain.mobile else config.chain.n)
    for k, point in enumerate(POINTS):
        for i in range(config.chain.N):
            assert J_links[k][i].shape == (3, width)
            np.testing.assert_allclose(J_links[k][i], fd[(point, i)], atol=FD_TOL,
                                       err_msg=f'{point} {i}')
    np.testing.assert_allclose(J_beta, fd['beta'], atol=FD_TOL)

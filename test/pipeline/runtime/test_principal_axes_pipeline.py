"""
body_frame.type principal_axes in the per-message pipeline: undefined shapes publish nothing.

At a regular hexagon (isotropic second moment) and at a U (ends across the major
axis) the update is dropped whole, as ``undefined_frame``: no twist, pose, TF
pose, connection or odometry, nothing non-finite, the inputs and the odometry
rolled back.  The odometry then resumes as after any dropped message: the
twist held since the last published stamp is integrated over the gap, which
is checked here against the matrix exponential of the tests' support.
"""

import math

import numpy as np
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED, UNDEFINED_FRAME
import pytest
from support.chains import U_CHAIN
from support.reference_kinematics import expm, hat, mat, xyt

HEXAGON = {
    'chain.link_names': [f'l{i}' for i in range(6)], 'chain.link_lengths': [1.0] * 6,
    'chain.joint_names': [f'j{i}' for i in range(5)], 'chain.base_link': 'l2',
    'body_frame.type': 'principal_axes', 'body_frame.offset': [0.1, -0.05, 0.3],
}
EVERYTHING = {
    'publish.frames': ['proximal', 'medial', 'distal'],
    'odometry.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True, 'tf.enabled': True,
    'publish.connection': True, 'publish.power': True,
}
CASES = {
    'hexagon_connection': (dict(HEXAGON, **{'twist.source': 'connection'}),
                           [2 * math.pi / 6] * 5, 'isotropic', [0.4] * 5),
    'hexagon_base_input': (HEXAGON, [2 * math.pi / 6 + 1e-6] * 5, 'isotropic', [0.4] * 5),
    'u_body_input': (dict(U_CHAIN, **{'twist.input_frame': 'body'}),
                     [math.pi / 2, math.pi / 2], 'projection on the major axis vanishes',
                     [math.pi / 2 + 0.2, math.pi / 2 - 0.1]),
    'u_spatial': (dict(U_CHAIN, **{'publish.representation': 'spatial',
                                   'twist.covariance': True,
                                   'joint_states.velocity_variance': [0.01]}),
                  [math.pi / 2 + 1e-5, math.pi / 2 - 1e-5],
                  'projection on the major axis vanishes', [math.pi / 2 + 0.2, math.pi / 2 - 0.1]),
}


@pytest.mark.parametrize('case', CASES)
def test_an_undefined_shape_drops_the_update_and_the_odometry_resumes(case):
    params, undefined, words, fine = CASES[case]
    config = build_config({**params, **EVERYTHING})
    pipeline = Pipeline(config)
    names = list(config.chain.joint_names)
    rates = [0.3] * len(names)
    xi = [0.2, -0.1, 0.3]

    def send(t, shape):
        if params.get('twist.source') != 'connection':
            assert pipeline.body_twist(t, xi) is None
        return pipeline.joint_state(t, names, shape, rates)

    first, second = send(1.0, fine), send(1.1, fine)
    assert first.outcome == PUBLISHED and second.outcome == PUBLISHED, second.reason
    pose, held = second.world.pose, second.world.xi_beta
    dropped = send(1.2, undefined)
    assert dropped.outcome == UNDEFINED_FRAME
    assert 'principal_axes is undefined at this shape: the' in dropped.reason
    assert words in dropped.reason and dropped.reason.endswith('; dropped')
    assert all(getattr(dropped, name) is None for name in dropped._fields
               if name not in ('outcome', 'reason', 'events')), dropped
    assert [event.kind for event in dropped.events] == [UNDEFINED_FRAME]
    after = send(1.3, fine)
    assert after.outcome == PUBLISHED, after.reason
    for update in (first, second, after):
        assert np.all(np.isfinite(update.beta)) and np.all(np.isfinite(update.connection))
        if params.get('twist.source') == 'connection':
            # xi_beta = -A_beta r_dot: the published connection is that of the published beta.
            np.testing.assert_allclose(update.beta, -np.asarray(update.connection) @ rates,
                                       atol=1e-12)
    # The dropped stamp never came: the held twist carries the odometry from 1.1 s to 1.3 s.
    expected = xyt(mat(pose) @ expm(hat(np.asarray(held) * 0.2)))
    np.testing.assert_allclose(after.world.pose[:2], expected[:2], atol=1e-12)
    assert abs(math.remainder(after.world.pose[2] - expected[2], 2 * math.pi)) < 1e-12
    # The shape was rolled back with it: the next update's shape is that of 1.3 s.
    np.testing.assert_allclose(pipeline.inputs.r, fine)

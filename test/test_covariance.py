"""
Covariance propagation against Monte Carlo sampling of the kinematics.

Each case draws S = 10^5 input twists xi ~ N(mu, Sigma_xi) and joint rates
r_dot ~ N(mu_r, diag(variance)) at one configuration r, pushes every sample
through the batch kinematics (:func:`body_velocities`, not the Jacobians the
propagation uses) and compares the sample covariance of every published
twist with the propagated one.

Tolerance: for S Gaussian samples the sample covariance entry s_ij has
standard error sqrt((Sigma_ii Sigma_jj + Sigma_ij^2) / (S - 1)) (the variance
of a Wishart entry).  Entries may differ by 5 standard errors: with about
a hundred entries per case the chance of a false failure is below 1e-4
(and the seeds are fixed), while a wrong map (a transposed or missing
term, a wrong frame) is off by far more than the 2 % that 5 standard errors
allow on the diagonal.
"""

import numpy as np
from planar_kinematics.body_frame import body_velocities, BodyFrame
from planar_kinematics.chain import Chain, POINTS
from planar_kinematics.covariance import covariances, PLANAR, planar_block
import pytest

S = 100_000


def _spd(rng, scale):
    A = rng.normal(size=(3, 3)) * scale
    return A @ A.T + 1e-3 * np.diag(scale ** 2)


def _check(sample_cov, predicted):
    d = np.diag(predicted)
    standard_error = np.sqrt((np.outer(d, d) + predicted ** 2) / (S - 1))
    assert np.all(np.abs(sample_cov - predicted) <= 5.0 * standard_error + 1e-15), (
        sample_cov, predicted)


CASES = {
    'mobile, base input, revolute': (
        {'link_names': list('abcde'), 'link_lengths': [0.3, 0.2, 0.25, 0.2, 0.35],
         'joint_names': ['j1', 'j2', 'j3', 'j4']},
        {'kind': 'com_mean'}, 'base'),
    'mobile, body input, prismatic, offset beta': (
        {'link_names': list('abcd'), 'link_lengths': [0.3, 0.2, 0.25, 0.4],
         'joint_names': ['j1', 'j2', 'j3'],
         'joint_types': ['revolute', 'prismatic', 'revolute'], 'link_masses': [1, 2, 1, 3],
         'base_link': 'a'},
        {'kind': 'com_mean', 'offset': [0.1, -0.05, 0.3]}, 'body'),
    'mobile, body input, link beta': (
        {'link_names': list('abc'), 'link_lengths': [0.5, 0.3, 0.4],
         'joint_names': ['j1', 'j2']},
        {'kind': 'link', 'link': 'c', 'point': 'distal'}, 'body'),
    'fixed arm': (
        {'link_names': list('abc'), 'link_lengths': [0.4, 0.3, 0.2],
         'joint_names': ['j1', 'j2', 'j3'], 'joint_types': ['revolute', 'prismatic', 'revolute'],
         'base': 'fixed', 'base_pose': [0.2, -0.1, 0.5]},
        {'kind': 'centered'}, 'base'),
}


@pytest.mark.parametrize('case', sorted(CASES))
def test_propagated_covariance_matches_monte_carlo(case):
    chain_kw, frame_kw, input_frame = CASES[case]
    chain = Chain.from_description(**chain_kw)
    body_frame = BodyFrame.from_description(chain, **frame_kw)
    rng = np.random.default_rng(sorted(CASES).index(case))
    r = rng.uniform(-1.2, 1.2, chain.n)
    mu_xi = rng.normal(size=3)
    sigma_xi = _spd(rng, np.array([0.2, 0.1, 0.5]))
    variance = rng.uniform(0.01, 0.2, chain.n)
    mu_r = rng.normal(size=chain.n)
    xi = rng.multivariate_normal(mu_xi, sigma_xi, size=S)
    r_dot = mu_r + rng.normal(size=(S, chain.n)) * np.sqrt(variance)
    links, beta = body_velocities(body_frame, r, r_dot, xi, input_frame)
    predicted_links, predicted_beta = covariances(body_frame, r, sigma_xi, variance,
                                                  input_frame)
    for point in range(3):
        for i in range(chain.N):
            _check(np.cov(links[point][:, i, :], rowvar=False), predicted_links[point][i])
    _check(np.cov(beta, rowvar=False), predicted_beta)
    if input_frame == 'body':
        # beta's velocity is the input itself.
        assert np.allclose(predicted_beta, sigma_xi, atol=1e-14)


def test_zero_variances_give_zero_and_points_not_asked_for_are_none():
    chain = Chain.from_description(link_names=['a', 'b'], link_lengths=[1, 1],
                                   joint_names=['j'])
    body_frame = BodyFrame.from_description(chain)
    links, beta = covariances(body_frame, [0.4], np.zeros((3, 3)), [0.0], points=('medial',))
    assert links.f is None and links.h is None
    assert np.all(links.g == 0.0) and np.all(beta == 0.0)
    assert set(POINTS) == {'proximal', 'medial', 'distal'}


def test_planar_block_is_x_y_yaw_of_the_ros_6x6():
    full = np.arange(36.0).reshape(6, 6)
    assert PLANAR == (0, 1, 5)
    assert np.array_equal(planar_block(full.ravel()),
                          [[0, 1, 5], [6, 7, 11], [30, 31, 35]])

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

from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain, POINTS
from planar_kinematics.core.covariance import covariances, linear_maps, PLANAR, planar_block
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import NON_FINITE, Pipeline, PUBLISHED
from planar_kinematics.ros import messages
import pytest
from support.harness import stamp_msg
from support.model import model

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


@pytest.mark.parametrize('case', sorted(CASES))
def test_maps_are_the_iterative_jacobians(case):
    """A_p = Ad_p^-1 [I S_i] equals Chain.jacobians / BodyFrame.jacobian (eq. 2.37)."""
    chain_kw, frame_kw, _ = CASES[case]
    chain = Chain.from_description(**chain_kw)
    body_frame = BodyFrame.from_description(chain, **frame_kw)
    r = np.random.default_rng(11).uniform(-1.5, 1.5, chain.n)
    maps = linear_maps(body_frame, r, 'base')
    for A, J in zip(maps.links, chain.jacobians(r)):
        assert np.allclose(A, J, atol=1e-12)
    assert np.allclose(maps.beta, body_frame.jacobian(r), atol=1e-12)
    if chain.mobile:
        # Input xi_beta: the same velocities as through the core's own inverse map.
        body = linear_maps(body_frame, r, 'body')
        rng = np.random.default_rng(12)
        xi_beta, r_dot = rng.normal(size=3), rng.normal(size=chain.n)
        xi_b = body_frame.xi_b_from_xi_beta(r, r_dot, xi_beta)
        for A, A_body in zip(maps.links, body.links):
            assert np.allclose(A_body @ np.concatenate([xi_beta, r_dot]),
                               A @ np.concatenate([xi_b, r_dot]), atol=1e-12)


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


# -- the pipeline (what the node publishes) --------------------------------------

PARAMS = {'chain.link_names': ['a', 'b', 'c', 'd'], 'chain.link_lengths': [0.3, 0.2, 0.25, 0.4],
          'chain.joint_names': ['j1', 'j2', 'j3'], 'twist.covariance': True,
          'publish.frames': ['proximal', 'medial'],
          'joint_states.velocity_variance': [0.02, 0.05, 0.01]}


def _full(sigma):
    full = np.zeros((6, 6))
    full[np.ix_(PLANAR, PLANAR)] = sigma
    full[2, 2] = full[3, 3] = full[4, 4] = 1e6   # z and roll/pitch: ignored
    return full.ravel().tolist()


@pytest.mark.parametrize('input_frame', ['base', 'body'])
def test_pipeline_covariances_match_monte_carlo(input_frame):
    config = build_config({**PARAMS, 'twist.input_frame': input_frame})
    rng = np.random.default_rng(7)
    r, r_dot, xi = rng.uniform(-1, 1, 3), rng.normal(size=3), rng.normal(size=3)
    sigma_xi = _spd(rng, np.array([0.1, 0.2, 0.3]))
    pipeline = Pipeline(config)
    assert pipeline.body_twist(1.0, xi.tolist(), _full(sigma_xi)) is None
    update = pipeline.joint_state(1.0, ['j1', 'j2', 'j3'], r.tolist(), r_dot.tolist())
    assert update.outcome == PUBLISHED
    c = update.covariances
    assert c.links.h is None and c.sigma_links.h is None
    assert np.allclose(c.links.g, update.links.g) and np.allclose(c.beta, update.beta)
    variance = np.array(PARAMS['joint_states.velocity_variance'])
    xi_samples = rng.multivariate_normal(xi, sigma_xi, size=S)
    r_dot_samples = r_dot + rng.normal(size=(S, 3)) * np.sqrt(variance)
    links, beta = body_velocities(config.body_frame.frame, r, r_dot_samples, xi_samples,
                                  input_frame)
    for point in (0, 1):
        for i in range(4):
            _check(np.cov(links[point][:, i, :], rowvar=False), c.sigma_links[point][i])
    _check(np.cov(beta, rowvar=False), c.sigma_beta)


def test_pipeline_drops_bad_covariances_and_non_finite_results_whole():
    pipeline = Pipeline(build_config(PARAMS))
    names = ['j1', 'j2', 'j3']
    bad = _full(np.eye(3))
    bad[7] = float('nan')
    assert pipeline.body_twist(1.0, [0.1, 0, 0], bad).kind == 'covariance'
    assert pipeline.body_twist(1.0, [0.1, 0, 0], [0.0] * 35).kind == 'covariance'
    assert pipeline.body_twist(1.0, [0.1, 0, 0], _full(-np.eye(3))).kind == 'covariance'
    # Not symmetric, and symmetric with a positive diagonal but an eigenvalue -1.
    assert pipeline.body_twist(1.0, [0.1, 0, 0], _full(np.triu(np.ones((3, 3))))).kind == \
        'covariance'
    assert pipeline.body_twist(1.0, [0.1, 0, 0], _full(
        np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))).kind == 'covariance'
    assert pipeline.inputs.xi is None   # none of them was taken
    # Finite, but M Sigma M^T overflows.
    assert pipeline.body_twist(1.0, [0.1, 0, 0], _full(1e308 * np.ones((3, 3)))) is None
    update = pipeline.joint_state(1.0, names, [0.1, 0.2, 0.3], [1.0, 1.0, 1.0])
    assert update.outcome == NON_FINITE
    assert not pipeline.inputs.has_r.any()   # rolled back: as if it never came
    assert pipeline.body_twist(1.1, [0.1, 0, 0], _full(0.01 * np.eye(3))) is None
    assert pipeline.joint_state(1.1, names, [0.1, 0.2, 0.3], [1, 1, 1]).outcome == PUBLISHED


def test_pipeline_assumed_zero_twist_has_only_the_joint_rate_part():
    config = build_config({**PARAMS, 'twist.assume_zero': True, 'twist.input_frame': 'body'})
    pipeline = Pipeline(config)
    update = pipeline.joint_state(1.0, ['j1', 'j2', 'j3'], [0.3, -0.2, 0.5], [0, 0, 0])
    assert update.outcome == PUBLISHED
    # Input beta assumed exactly zero: beta's covariance is zero; the links' come from r_dot.
    assert np.all(update.covariances.sigma_beta == 0.0)
    assert np.all(np.diag(update.covariances.sigma_links.g[0]) > 0.0)


def test_a_twist_gone_stale_under_assume_zero_leaves_no_covariance_behind():
    # The covariance of a twist no longer used must not be published with the zero
    # twist that replaced it.
    config = build_config({**PARAMS, 'twist.assume_zero': True, 'twist.input_frame': 'body',
                           'twist.timeout': 0.5})
    pipeline = Pipeline(config)
    names, r, r_dot = ['j1', 'j2', 'j3'], [0.3, -0.2, 0.5], [0.4, -0.3, 0.2]
    sigma_xi = _spd(np.random.default_rng(5), np.array([0.1, 0.2, 0.3]))
    assert pipeline.body_twist(1.0, [0.2, 0.0, 0.1], _full(sigma_xi)) is None
    fresh = pipeline.joint_state(1.0, names, r, r_dot)
    assert fresh.outcome == PUBLISHED
    # beta's velocity is the input, so is its covariance.
    assert np.allclose(fresh.covariances.sigma_beta, sigma_xi, atol=1e-15)
    # 0.75 s later the twist is older than twist.timeout: xi_beta = 0 is assumed, exactly.
    stale = pipeline.joint_state(1.75, names, r, r_dot)
    assert stale.outcome == PUBLISHED
    assert np.allclose(stale.beta, 0.0, atol=1e-12)
    assert np.all(stale.covariances.sigma_beta == 0.0)
    # The links' covariance is that of the joint rates alone: Monte Carlo with xi_beta = 0.
    variance = np.array(PARAMS['joint_states.velocity_variance'])
    rng = np.random.default_rng(6)
    r_dot_samples = np.array(r_dot) + rng.normal(size=(S, 3)) * np.sqrt(variance)
    links, _ = body_velocities(config.body_frame.frame, np.array(r), r_dot_samples, np.zeros(3),
                               'body')
    for point in (0, 1):
        for i in range(4):
            _check(np.cov(links[point][:, i, :], rowvar=False),
                   stale.covariances.sigma_links[point][i])


# -- messages -----------------------------------------------------------------------

def test_messages_put_the_planar_block_at_x_y_yaw_and_the_pose_diagonal():
    sigma = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 5.0], [3.0, 5.0, 6.0]])
    message = messages.twist_with_covariance_message('robot/link_1')
    messages.fill_twist_with_covariance(message, stamp_msg(2.5), [0.1, 0.2, 0.3], sigma)
    assert message.header.frame_id == 'robot/link_1'
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (2, 500000000)
    assert (message.twist.twist.linear.x, message.twist.twist.linear.y,
            message.twist.twist.angular.z) == (0.1, 0.2, 0.3)
    full = np.array(message.twist.covariance).reshape(6, 6)
    assert full[0, 0] == 1.0 and full[0, 5] == 3.0 and full[5, 1] == 5.0 and full[5, 5] == 6.0
    assert np.array_equal(planar_block(message.twist.covariance), sigma)
    assert np.count_nonzero(full) == 9
    odometry = Odometry()
    messages.set_covariance_diagonal(odometry.pose.covariance, [1, 2, 3, 4, 5, 6])
    assert np.array_equal(np.array(odometry.pose.covariance).reshape(6, 6),
                          np.diag([1.0, 2, 3, 4, 5, 6]))


# -- the node -------------------------------------------------------------------------

NODE = {**PARAMS, 'twist.input_frame': 'body', 'odometry.enabled': True,
        'publish.frames': ['medial'],
        'odometry.pose_covariance_diagonal': [0.01, 0.02, 1e3, 1e3, 1e3, 0.05]}
COV_TOPICS = ['link_twists_cov/a', 'link_twists_cov/b', 'link_twists_cov/c',
              'link_twists_cov/d', 'body_frame/twist_cov']


def _graph(graph_of, params, topics):
    """Return a Graph of the node on params, sending twists with covariance, recording topics."""
    return graph_of(params, model=False, twist_type=TwistWithCovarianceStamped,
                    subscribe=topics)


@pytest.mark.ros
def test_node_publishes_propagated_covariances_and_odometry_covariances(graph_of):
    topics = dict.fromkeys(COV_TOPICS, TwistWithCovarianceStamped)
    topics.update({'odom': Odometry, 'link_twists/b': TwistStamped})
    graph = _graph(graph_of, NODE, topics)
    received = graph.messages
    rng = np.random.default_rng(3)
    sigma_xi = _spd(rng, np.array([0.1, 0.2, 0.3]))
    r, r_dot = [0.3, -0.4, 0.8], [0.5, -1.0, 0.25]
    for k, t in enumerate((1.0, 1.25)):
        stamp = graph.twist((0.4, 0.0, 0.1), t, covariance=_full(sigma_xi))
        graph.probe.send_joints(['j1', 'j2', 'j3'], r, r_dot, stamp)
        assert graph.spin_until(lambda: all(len(received[topic]) == k + 1 for topic in topics))
    # Independent of the propagation: beta's velocity is the input, so is its covariance.
    beta = received['body_frame/twist_cov'][-1]
    assert beta.header.frame_id == 'body'
    assert np.allclose(planar_block(beta.twist.covariance), sigma_xi, atol=1e-15)
    odom = received['odom'][-1]
    assert np.allclose(planar_block(odom.twist.covariance), sigma_xi, atol=1e-15)
    assert np.array_equal(np.array(odom.pose.covariance).reshape(6, 6),
                          np.diag(NODE['odometry.pose_covariance_diagonal']))
    # The links: the Monte Carlo-checked propagation, on the twists of link_twists, for the
    # body frame the parameters describe (support.model builds it from the core directly).
    expected, _ = covariances(model(NODE).body_frame, r, sigma_xi,
                              PARAMS['joint_states.velocity_variance'], 'body')
    for i, name in enumerate('abcd'):
        message = received[f'link_twists_cov/{name}'][-1]
        assert message.header.frame_id == name
        assert np.allclose(planar_block(message.twist.covariance), expected.g[i],
                           rtol=1e-12, atol=1e-15)
    plain, with_covariance = received['link_twists/b'][-1], received['link_twists_cov/b'][-1]
    assert plain.twist == with_covariance.twist.twist
    # An update whose covariance overflows publishes nothing at all.
    stamp = graph.twist((0.4, 0.0, 0.1), 1.5, covariance=_full(1e308 * np.ones((3, 3))))
    graph.probe.send_joints(['j1', 'j2', 'j3'], r, r_dot, stamp)
    graph.spin_for(0.3)
    assert all(len(received[topic]) == 2 for topic in topics)


@pytest.mark.ros
def test_covariance_topics_carry_frame_prefix_in_their_frame_ids(graph_of):
    # A multi-robot filter looks the frame up by these ids: robot2/<link> and robot2/body,
    # as the parameters name them (read here by a subscriber of another node).
    params = {**NODE, 'frame_prefix': 'robot2/', 'body_frame.name': 'trunk'}
    expected = {f'link_twists_cov/{name}': f'robot2/{name}' for name in 'abcd'}
    expected['body_frame/twist_cov'] = 'robot2/trunk'
    graph = _graph(graph_of, params, dict.fromkeys(expected, TwistWithCovarianceStamped))
    received = graph.messages
    stamp = graph.twist((0.0, 0.0, 0.0), 1.0, covariance=_full(0.01 * np.eye(3)))
    graph.probe.send_joints(['j1', 'j2', 'j3'], [0.3, -0.4, 0.8], [0.5, -1.0, 0.25], stamp)
    assert graph.spin_until(lambda: all(received[topic] for topic in expected))
    assert {topic: received[topic][-1].header.frame_id for topic in expected} == expected


@pytest.mark.ros
def test_switching_twist_covariance_at_run_time_changes_the_input_type_and_topics(graph_of):
    params = {**PARAMS, 'twist.covariance': False}
    graph = graph_of(params, model=False)
    # One process is one DDS participant: no probe publisher of either type on body_twist.
    graph.probe.node.destroy_publisher(graph.probe.twist_pub)

    def body_twist_type():
        infos = graph.endpoints('body_twist', publishers=False)
        return [info.topic_type for info in infos]

    def published(topic):
        return bool(graph.endpoints(topic))

    assert body_twist_type() == ['geometry_msgs/msg/TwistStamped']
    assert not published('body_frame/twist_cov')
    result = graph.set_parameters({'twist.covariance': True})[0]
    assert result.successful, result.reason
    assert graph.spin_until(
        lambda: body_twist_type() == ['geometry_msgs/msg/TwistWithCovarianceStamped'])
    assert graph.spin_until(lambda: published('link_twists_cov/a_proximal')
                            and published('body_frame/twist_cov'))
    result = graph.set_parameters({'joint_states.velocity_variance': [0.1, 0.2]})[0]
    assert not result.successful
    assert result.reason.startswith('joint_states.velocity_variance has 2 values')
    graph.set_parameters({'twist.covariance': False})
    assert graph.spin_until(lambda: body_twist_type() == ['geometry_msgs/msg/TwistStamped'])
    assert graph.spin_until(lambda: not published('body_frame/twist_cov'))

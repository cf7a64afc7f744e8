"""
In-process tests of the node's world-frame outputs (odometry, poses, markers, Jacobians).

As in test_node_inprocess: conftest's ``graph_of`` (support.harness.Graph), the
node seen only through its topics, /diagnostics, parameters, odometry/reset
and the ROS graph.  Stamps are dyadic (exact in sec + nanosec), and every body
twist has a long twist.timeout so that one twist serves a whole test.

Expected values come from closed forms written here (the constant-twist circle,
the three-link forward kinematics multiplied out by hand) and from finite
differences of world poses (support.oracles), never from planar_kinematics.core.world.
"""

import math

from geometry_msgs.msg import PoseArray
from nav_msgs.msg import Odometry
import numpy as np
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from support import reference_kinematics as ref
from support.chains import FIXED_RP_TOOL, UNEQUAL_THREE
from support.harness import stamp_seconds
from support.model import model
from support.oracles import check_outputs, expected_fd, fd_jacobians, fd_representations
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import Marker, MarkerArray

pytestmark = pytest.mark.ros

TOL = 1e-9
FD_TOL = 1e-6

# Unequal links on link2; one body twist serves a whole test.
CHAIN = dict(UNEQUAL_THREE, **{'twist.timeout': 1000.0})
# beta = the base link's medial frame, so xi_beta is the input twist itself.
BETA_IS_BASE = dict(CHAIN, **{'body_frame.type': 'link', 'body_frame.link': 'link2',
                              'body_frame.point': 'medial', 'odometry.enabled': True,
                              'odometry.world_frame': 'world', 'frame_prefix': 'robot1/'})


def world_topics(params):
    """Return topic -> message type of every world-frame output the params enable."""
    m = model(params)
    topics = {}
    if params.get('odometry.enabled'):
        topics['odom'] = Odometry
    if params.get('publish.link_poses'):
        topics['link_poses'] = PoseArray
        if params.get('odometry.enabled'):
            topics['link_poses/world'] = PoseArray
    if params.get('publish.markers'):
        topics['markers'] = MarkerArray
    if params.get('publish.jacobians'):
        for topic, _, _, _ in m.link_frames():
            topics['jacobians/' + topic.split('/', 1)[1]] = Float64MultiArray
        topics['jacobians/body_frame'] = Float64MultiArray
    if params.get('publish.aggregate'):
        topics['link_twists_all'] = MultiDOFJointTrajectory
    return topics


def world_graph(graph_of, params):
    """Return a Graph of params whose probe records every world output they enable."""
    return graph_of(params, subscribe=world_topics(params))


def reset(graph):
    """Call odometry/reset and return the response."""
    client = graph.probe.node.create_client(Trigger, 'odometry/reset')
    try:
        assert graph.spin_until(client.service_is_ready), 'no odometry/reset'
        future = client.call_async(Trigger.Request())
        assert graph.spin_until(future.done), 'odometry/reset did not answer'
        return future.result()
    finally:
        graph.probe.node.destroy_client(client)


def circle(xi, t):
    """Return exp(t xi) from the identity: x = (v_x sin(w t) - v_y (1 - cos(w t))) / w, ..."""
    vx, vy, w = xi
    s, c = math.sin(w * t), math.cos(w * t)
    return np.array([(vx * s - vy * (1.0 - c)) / w, (vx * (1.0 - c) + vy * s) / w, w * t])


def pose_of(pose):
    """Return (x, y, theta) of a geometry_msgs/Pose, checking it is planar."""
    q = pose.orientation
    assert (pose.position.z, q.x, q.y) == (0.0, 0.0, 0.0)
    assert abs(q.z * q.z + q.w * q.w - 1.0) < 1e-12
    return np.array([pose.position.x, pose.position.y, 2.0 * math.atan2(q.z, q.w)])


def assert_pose(got, expected, tol=TOL):
    """Assert two poses are equal, angles modulo 2 pi."""
    np.testing.assert_allclose(got[:2], expected[:2], rtol=0, atol=tol)
    assert abs(math.remainder(got[2] - expected[2], 2.0 * math.pi)) < tol, (got, expected)


def three_link_medial_in_beta(params, r):
    """
    Return the medial frames of the three-link chain relative to com_mean beta, by hand.

    Base link2: g_2 = e, f_2 = g_2 (-l_2/2, 0, 0), h_1 = f_2 (0, 0, -alpha_1),
    g_1 = h_1 (-l_1/2, 0, 0); h_2 = g_2 (l_2/2, 0, 0), f_3 = h_2 (0, 0, alpha_2),
    g_3 = f_3 (l_3/2, 0, 0).  beta: the length-weighted (uniform density) mean of
    the medial positions and of the link angles (-alpha_1, 0, alpha_2).
    """
    l1, l2, l3 = params['chain.link_lengths']
    a1, a2 = r
    g2 = np.eye(3)
    g1 = ref.trans_x(-l2 / 2) @ ref.rot_z(-a1) @ ref.trans_x(-l1 / 2)
    g3 = ref.trans_x(l2 / 2) @ ref.rot_z(a2) @ ref.trans_x(l3 / 2)
    w = np.array([l1, l2, l3]) / (l1 + l2 + l3)
    xy = w[0] * g1[:2, 2] + w[1] * g2[:2, 2] + w[2] * g3[:2, 2]
    beta = ref.mat([xy[0], xy[1], w[0] * -a1 + w[2] * a2])
    return [ref.inv(beta) @ g for g in (g1, g2, g3)]


# -- everything off: today's behaviour ---------------------------------------------------

def test_world_outputs_are_off_by_default_and_twists_unchanged(graph_of):
    h = world_graph(graph_of, CHAIN)
    xi, r, r_dot = np.array([0.3, -0.1, 0.6]), [0.4, -0.7], [0.2, 0.5]
    h.twist(xi, 3.0)
    sent = h.joints(r, r_dot, 3.0)
    check_outputs(h.model, h.wait(sent), r, r_dot, xi, sent)
    names = {name for name, _ in h.probe.node.get_topic_names_and_types()}
    assert not {n for n in names if n in ('/odom', '/markers') or n.startswith(
        ('/link_poses', '/jacobians'))}, sorted(names)
    response = reset(h)
    assert not response.success and 'odometry.enabled' in response.message


# -- odometry ----------------------------------------------------------------------------

def test_odometry_follows_the_closed_form_circle(graph_of):
    h = world_graph(graph_of, BETA_IS_BASE)
    xi = np.array([0.4, -0.25, 1.3])
    r = [0.3, -0.2]
    h.twist(xi, 1.0)
    rng = np.random.default_rng(11)
    t = 20.0
    first = None
    for k in range(25):
        t += int(rng.integers(1, 40)) / 256.0          # irregular, exact dyadic steps
        sent = h.joints(r, [0.0, 0.0], t)
        odom = h.at('odom', sent)
        first = stamp_seconds(sent) if first is None else first
        assert odom.header.frame_id == 'world' and odom.child_frame_id == 'robot1/body'
        assert_pose(pose_of(odom.pose.pose), circle(xi, stamp_seconds(sent) - first))
        v = odom.twist.twist
        np.testing.assert_allclose([v.linear.x, v.linear.y, v.angular.z], xi, atol=1e-12)
        assert (v.linear.z, v.angular.x, v.angular.y) == (0.0, 0.0, 0.0)
        if k == 0:
            # The body-frame twists are as without odometry.
            check_outputs(h.model, h.wait(sent), r, [0.0, 0.0], xi, sent)


def test_out_of_order_and_repeated_stamps_are_skipped_with_a_warning(graph_of):
    h = world_graph(graph_of, BETA_IS_BASE)
    xi = np.array([-0.3, 0.5, 0.9])
    r = [0.1, 0.6]
    h.twist(xi, 1.0)
    h.at('odom', h.joints(r, [0.0, 0.0], 10.0))
    h.at('odom', h.joints(r, [0.0, 0.0], 10.5))
    early = h.joints(r, [0.0, 0.0], 10.25)
    h.joints(r, [0.0, 0.0], 10.5)
    last = h.at('odom', h.joints(r, [0.0, 0.0], 11.0))
    assert [stamp_seconds(m.header.stamp) for m in h.messages['odom']] == [10.0, 10.5, 11.0]
    assert_pose(pose_of(last.pose.pose), circle(xi, 1.0))
    assert h.spin_until(lambda: h.probe.warnings('odometry', 'skipped'))
    # publish.representation body: the twists of the skipped stamp are published as today.
    check_outputs(h.model, h.wait(early), r, [0.0, 0.0], xi, early)


def test_reset_service_restarts_at_the_identity(graph_of):
    h = world_graph(graph_of, BETA_IS_BASE)
    xi = np.array([0.5, 0.2, -0.7])
    r = [0.0, 0.0]
    h.twist(xi, 1.0)
    h.at('odom', h.joints(r, [0.0, 0.0], 30.0))
    moved = h.at('odom', h.joints(r, [0.0, 0.0], 31.5))
    assert np.linalg.norm(pose_of(moved.pose.pose)) > 0.5
    response = reset(h)
    assert response.success, response.message
    start = h.at('odom', h.joints(r, [0.0, 0.0], 32.0))
    assert_pose(pose_of(start.pose.pose), np.zeros(3))
    after = h.at('odom', h.joints(r, [0.0, 0.0], 32.75))
    assert_pose(pose_of(after.pose.pose), circle(xi, 0.75))


def test_fixed_chain_refuses_odometry(ros_context):
    with pytest.raises(ValueError, match='odometry.enabled'):
        KinematicsNode(context=ros_context, parameter_overrides=[
            Parameter(name, value=value)
            for name, value in dict(FIXED_RP_TOOL, **{'odometry.enabled': True}).items()])


# -- link poses and markers ----------------------------------------------------------------

def test_link_poses_in_beta_and_in_the_world(graph_of):
    params = dict(CHAIN, **{'odometry.enabled': True, 'publish.link_poses': True,
                            'frame_prefix': 'r1/'})
    h = world_graph(graph_of, params)
    xi, r = np.array([0.35, 0.15, 0.8]), [0.45, -0.9]
    h.twist(xi, 1.0)
    h.at('odom', h.joints(r, [0.0, 0.0], 7.0))
    sent = h.joints(r, [0.0, 0.0], 7.5)
    odom, local, world = (h.at(t, sent) for t in ('odom', 'link_poses', 'link_poses/world'))
    # Constant shape and xi: beta moves with a constant body velocity (finite differences).
    xi_beta = expected_fd(h.model, r, [0.0, 0.0], xi)['body_frame/twist']
    G = pose_of(odom.pose.pose)
    assert_pose(G, ref.xyt(ref.expm(ref.hat(0.5 * xi_beta))), FD_TOL)
    assert local.header.frame_id == 'r1/body' and world.header.frame_id == 'odom'
    expected = three_link_medial_in_beta(params, r)
    assert len(local.poses) == len(world.poses) == 3
    for i in range(3):
        assert_pose(pose_of(local.poses[i]), ref.xyt(expected[i]))
        assert_pose(pose_of(world.poses[i]), ref.xyt(ref.mat(G) @ expected[i]))


def test_markers_draw_every_link_and_beta_with_stable_ids(graph_of):
    params = dict(CHAIN, **{'publish.markers': True, 'frame_prefix': 'r1/'})
    h = world_graph(graph_of, params)
    h.twist([0.1, 0.0, 0.2], 1.0)
    arrays = []
    for k, (t, r) in enumerate(((4.0, [0.3, 0.5]), (4.25, [-0.6, 1.1]))):
        sent = h.joints(r, [0.0, 0.0], t)
        assert h.spin_until(lambda: len(h.messages['markers']) > k)
        arrays.append((r, h.messages['markers'][k].markers))
        assert all(m.header.stamp == sent for m in arrays[-1][1])
    first, second = arrays[0][1], arrays[1][1]
    assert first[0].action == Marker.DELETEALL, 'the first array clears older markers'
    assert [(m.ns, m.id, m.type) for m in first[1:]] == [(m.ns, m.id, m.type) for m in second]
    assert [(m.ns, m.id, m.type) for m in second] == [
        ('links', 0, Marker.CUBE), ('links', 1, Marker.CUBE), ('links', 2, Marker.CUBE),
        ('body_frame', 0, Marker.ARROW)]
    for r, markers in arrays:
        markers = [m for m in markers if m.action == Marker.ADD]
        assert all(m.header.frame_id == 'r1/body' and m.frame_locked for m in markers)
        expected = three_link_medial_in_beta(params, r)
        for i, cube in enumerate(markers[:3]):
            assert cube.scale.x == params['chain.link_lengths'][i]
            assert cube.scale.y > 0 and cube.scale.z > 0 and cube.color.a > 0
            assert_pose(pose_of(cube.pose), ref.xyt(expected[i]))
        arrow = markers[3]
        assert (arrow.pose.position.x, arrow.pose.position.y) == (0.0, 0.0)
        assert arrow.pose.orientation.w == 1.0 and arrow.scale.x > 0


# -- velocity representations ---------------------------------------------------------------

@pytest.mark.parametrize('odometry', [True, False], ids=['odometry', 'no_odometry'])
@pytest.mark.parametrize('kind', ['spatial', 'world_aligned'])
def test_represented_twists_match_finite_differences_of_world_poses(graph_of, kind, odometry):
    params = dict(CHAIN, **{'publish.representation': kind, 'odometry.enabled': odometry,
                            'publish.frames': ['proximal', 'medial', 'distal'],
                            'body_frame.offset': [0.2, -0.1, 0.4], 'frame_prefix': 'r1/'})
    h = world_graph(graph_of, params)
    rng = np.random.default_rng(12)
    reference = 'odom' if odometry else 'r1/body'
    for k, t in enumerate((9.0, 9.5, 9.75)):
        r, r_dot = rng.uniform(-1.2, 1.2, 2), rng.uniform(-1.0, 1.0, 2)
        xi_b = rng.uniform(-1.0, 1.0, 3)
        h.twist(xi_b, t)
        sent = h.joints(r, r_dot, t)
        outputs = h.wait(sent)
        assert set(outputs) == set(h.model.topics())
        G = pose_of(h.at('odom', sent).pose.pose) if odometry else np.zeros(3)
        if odometry and k == 0:
            assert_pose(G, np.zeros(3))
        fd = fd_representations(h.model, G, r, r_dot, xi_b)
        column = 0 if kind == 'spatial' else 1
        keys = {topic: (point, i) for topic, _, point, i in h.model.link_frames()}
        keys['body_frame/twist'] = 'beta'
        for topic, msg in outputs.items():
            assert msg.header.frame_id == reference, topic
            got = [msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z]
            np.testing.assert_allclose(got, fd[keys[topic]][column], atol=FD_TOL,
                                       err_msg=f'{kind} {topic} at {t}')


def test_skipped_stamp_publishes_no_represented_twists(graph_of):
    params = dict(BETA_IS_BASE, **{'publish.representation': 'spatial'})
    h = world_graph(graph_of, params)
    h.twist([0.2, 0.1, 0.3], 1.0)
    h.wait(h.joints([0.1, 0.2], [0.0, 0.0], 12.0))
    repeated = h.joints([0.1, 0.2], [0.3, 0.0], 12.0)
    sentinel = h.joints([0.1, 0.2], [0.0, 0.0], 12.5)
    h.wait(sentinel)
    stamps = [stamp_seconds(m.header.stamp) for m in h.probe.received['body_frame/twist']]
    assert stamps == [12.0, 12.5], f'{stamps}: the repeated stamp {repeated} was published'


# -- Jacobians -------------------------------------------------------------------------------

@pytest.mark.parametrize('params', [
    dict(CHAIN, **{'publish.frames': ['proximal', 'medial', 'distal']}),
    FIXED_RP_TOOL], ids=['mobile3', 'fixed_rp'])
def test_jacobian_messages_layout_and_values(graph_of, params):
    params = dict(params, **{'publish.jacobians': True})
    h = world_graph(graph_of, params)
    m = h.model
    r = [0.7, -0.4] if m.mobile else [0.7, 0.3]
    if m.mobile:
        h.twist([0.1, 0.2, 0.3], 1.0)
    h.joints(r, [0.5, -0.5], 2.0)
    topics = world_topics(params)
    assert h.spin_until(lambda: all(h.messages[t] for t in topics))
    fd = fd_jacobians(m, np.array(r))
    columns = (['xi_b.v_x', 'xi_b.v_y', 'xi_b.omega'] if m.mobile else []) + m.joint_names
    width = len(columns)
    keys = {'jacobians/' + topic.split('/', 1)[1]: (point, i)
            for topic, _, point, i in m.link_frames()}
    keys['jacobians/body_frame'] = 'beta'
    assert set(keys) == set(topics)
    for topic, key in keys.items():
        (msg,) = h.messages[topic]
        rows, cols = msg.layout.dim
        assert (rows.label, rows.size, rows.stride) == ('rows:v_x,v_y,omega', 3, 3 * width)
        assert (cols.label, cols.size, cols.stride) == (
            'columns:' + ','.join(columns), width, width)
        assert msg.layout.data_offset == 0 and len(msg.data) == 3 * width
        np.testing.assert_allclose(np.reshape(msg.data, (3, width)), fd[key], atol=FD_TOL,
                                   err_msg=topic)


# -- runtime parameter changes -------------------------------------------------------------

def test_outputs_follow_runtime_parameter_changes(graph_of):
    h = world_graph(graph_of, dict(CHAIN, **{'publish.markers': True}))

    def publishers(topic):
        return len(h.endpoints(topic))
    assert h.spin_until(lambda: publishers('/markers') == 1)
    assert publishers('/odom') == 0
    results = h.set_parameters({'publish.markers': False, 'odometry.enabled': True,
                                'publish.jacobians': True})
    assert all(result.successful for result in results), results
    assert h.spin_until(lambda: publishers('/markers') == 0
                        and publishers('/odom') == 1
                        and publishers('/jacobians/body_frame') == 1)
    (result,) = h.set_parameters({'publish.representation': 'local'})
    assert not result.successful and result.reason.startswith('publish.representation')
    h.set_parameters({'publish.jacobians': False, 'odometry.enabled': False})
    assert h.spin_until(lambda: publishers('/odom') == 0
                        and publishers('/jacobians/body_frame') == 0)
    response = reset(h)
    assert not response.success and 'odometry.enabled' in response.message
    h.spin_for(0.05)


# -- every link frame in one message -----------------------------------------------------

def test_aggregate_holds_every_twist_and_pose_in_one_message(graph_of):
    params = dict(CHAIN, **{'publish.aggregate': True, 'frame_prefix': 'r1/',
                            'publish.frames': ['medial', 'distal']})
    h = world_graph(graph_of, params)
    xi, r, r_dot = np.array([0.3, -0.1, 0.6]), [0.4, -0.7], [0.2, 0.5]
    h.twist(xi, 1.0)
    sent = h.joints(r, r_dot, 2.0)
    twists = h.wait(sent)
    message = h.at('link_twists_all', sent)
    frames = [frame for _, frame, _, _ in h.model.link_frames()] + ['r1/body']
    assert message.header.frame_id == 'r1/body'
    assert list(message.joint_names) == frames
    (point,) = message.points
    assert len(point.transforms) == len(point.velocities) == len(frames)
    # The twists are those of the per-frame topics, in the same order.
    for (topic, _, _, _), twist in zip(h.model.link_frames() + [('body_frame/twist',) * 4],
                                       point.velocities):
        got = (twist.linear.x, twist.linear.y, twist.angular.z)
        sent_twist = twists[topic].twist
        assert got == (sent_twist.linear.x, sent_twist.linear.y, sent_twist.angular.z), topic
    # The medial poses relative to beta, multiplied out by hand; beta is the identity.
    expected = three_link_medial_in_beta(params, r)
    medial = [k for k, (_, _, point_name, _) in enumerate(h.model.link_frames())
              if point_name == 'medial']
    for i, k in enumerate(medial):
        transform = point.transforms[k]
        got = np.array([transform.translation.x, transform.translation.y,
                        2.0 * math.atan2(transform.rotation.z, transform.rotation.w)])
        assert_pose(got, ref.xyt(expected[i]))
    # A distal frame is its medial frame moved l/2 along the link.
    for i, k in enumerate(medial):
        transform = point.transforms[k + 3]
        got = np.array([transform.translation.x, transform.translation.y,
                        2.0 * math.atan2(transform.rotation.z, transform.rotation.w)])
        half = params['chain.link_lengths'][i] / 2
        assert_pose(got, ref.xyt(expected[i] @ ref.trans_x(half)))
    identity = point.transforms[-1]
    assert (identity.translation.x, identity.translation.y, identity.rotation.w) == (0, 0, 1)

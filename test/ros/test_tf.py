"""
TF on /tf: the node as a subprocess, /tf read in this (another) process, and in-process cases.

The done-when test: for both TF uses (alone: beta -> every published link
frame; beside robot_state_publisher: beta -> the URDF root link only), the
transforms odom -> beta -> link composed here, with 3x3 matrices written in
this file, equal the node's link_poses/world to 1e-9, and the proximal and
distal frames sit at -+ l/2 along their link's medial frame (chain.py's
definition, not the node's code).  Frame ids carry frame_prefix, the world
frame does not, and every transform carries the stamp of the twists.
"""

import math
import time

from geometry_msgs.msg import PoseArray, TwistStamped
import numpy as np
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import frame_ids
from planar_kinematics.ros import messages
import pytest
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from support.model import write_params
from tf2_msgs.msg import TFMessage

pytestmark = pytest.mark.ros

TOL = 1e-9
DEEP = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=200,
                  reliability=QoSReliabilityPolicy.RELIABLE,
                  durability=QoSDurabilityPolicy.VOLATILE)
SNAKE = {
    'chain.link_names': ['link1', 'link2', 'link3', 'link4'],
    'chain.link_lengths': [0.5, 0.75, 0.4, 0.9],
    'chain.link_masses': [1.0, 2.0, 1.5, 0.5],
    'chain.joint_names': ['j1', 'j2', 'j3'],
    'chain.joint_types': ['revolute', 'prismatic', 'revolute'],
    'body_frame.offset': [0.1, -0.05, 0.3],
    'twist.timeout': 1000.0,
    'odometry.enabled': True,
    'publish.link_poses': True,
    'frame_prefix': 'robot1/',
    'tf.enabled': True,
}
USES = {
    'alone': dict(SNAKE, **{'publish.frames': ['proximal', 'medial', 'distal'],
                            'tf.links': 'all'}),
    'robot_state_publisher': dict(SNAKE, **{'tf.links': 'link1'}),
}


def matrix(x, y, theta):
    """Return the homogeneous 3x3 matrix of a planar pose."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def planar(position, orientation):
    """Return the matrix of a planar pose message part, asserting it is planar."""
    assert position.z == 0.0 and orientation.x == 0.0 and orientation.y == 0.0
    assert orientation.z ** 2 + orientation.w ** 2 == pytest.approx(1.0, abs=1e-12)
    return matrix(position.x, position.y, 2.0 * math.atan2(orientation.z, orientation.w))


def of_transform(t):
    """Return the matrix of a geometry_msgs/Transform."""
    return planar(t.translation, t.rotation)


def listening(graph_of):
    """Return a Graph without a node, recording /tf, link_poses/world and a twist (DEEP)."""
    return graph_of(start=False, name='tf_probe', subscribe={
        '/tf': (TFMessage, DEEP), 'link_poses/world': (PoseArray, DEEP),
        'link_twists/link2': (TwistStamped, DEEP)})


def run(graph, process, params, stamps=8):
    """Send a twist and joint states with moving joints until `stamps` answers arrive."""
    probe = graph.probe
    assert graph.spin_until(lambda: (graph.matched() and probe.twist_pub.get_subscription_count())
                            or not process.alive(), 20.0), \
        f'no match with the node:\n{process.output()}'
    assert process.alive(), process.output()
    joints = params['chain.joint_names']
    rng = np.random.default_rng(7)
    r_dot = rng.uniform(-1.0, 1.0, len(joints))
    deadline = time.monotonic() + 20.0
    k = 0
    while len(answered(graph)) < stamps and time.monotonic() < deadline:
        t = 10.0 + k / 16.0
        probe.send_twist((0.3, -0.1, 0.4), t)
        r = np.array([0.4, 0.2, -0.7]) + (k / 16.0) * r_dot
        probe.send_joints(joints, r, r_dot, t)
        k += 1
        graph.spin_for(0.05)
    graph.spin_for(0.3)
    assert len(answered(graph)) >= stamps, f'only {len(answered(graph))} answers'


def answered(graph):
    """Return the stamps that have /tf, link_poses/world and a twist."""
    def keys(topic, stamp_of):
        return {(s.sec, s.nanosec) for s in map(stamp_of, graph.messages[topic])}
    tf = keys('/tf', lambda m: m.transforms[0].header.stamp)
    world = keys('link_poses/world', lambda m: m.header.stamp)
    twists = keys('link_twists/link2', lambda m: m.header.stamp)
    return sorted(tf & world & twists)


@pytest.mark.parametrize('use', sorted(USES))
def test_tf_from_another_process_composes_to_world_poses(node_process, graph_of, tmp_path,
                                                         use):
    params = USES[use]
    process = node_process('--ros-args', '--params-file',
                           write_params(tmp_path / 'params.yaml', params))
    graph = listening(graph_of)
    run(graph, process, params)
    prefix, names = params['frame_prefix'], params['chain.link_names']
    lengths = params['chain.link_lengths']
    beta = prefix + 'body'
    if use == 'alone':
        children = {prefix + f'{n}{s}': (i, s) for i, n in enumerate(names)
                    for s in ('_proximal', '', '_distal')}
    else:
        children = {prefix + 'link1': (0, '')}
    by_stamp = {}
    for message in graph.messages['/tf']:
        stamps = {(t.header.stamp.sec, t.header.stamp.nanosec) for t in message.transforms}
        assert len(stamps) == 1, 'one TFMessage, one stamp'
        by_stamp[stamps.pop()] = message
    world = {(m.header.stamp.sec, m.header.stamp.nanosec): m
             for m in graph.messages['link_poses/world']}
    for key in answered(graph):
        message = by_stamp[key]
        pairs = [(t.header.frame_id, t.child_frame_id) for t in message.transforms]
        # odom keeps its name; beta and the links carry frame_prefix; no frame twice.
        assert pairs[0] == ('odom', beta) and len(pairs) == 1 + len(children), pairs
        assert set(pairs[1:]) == {(beta, c) for c in children}, pairs
        odom_beta = of_transform(message.transforms[0].transform)
        for t in message.transforms[1:]:
            i, suffix = children[t.child_frame_id]
            composed = odom_beta @ of_transform(t.transform)
            pose = world[key].poses[i]
            medial = planar(pose.position, pose.orientation)
            # chain.py: f_i = g_i (-l_i/2, 0, 0), h_i = g_i (l_i/2, 0, 0).
            along = {'_proximal': -0.5, '': 0.0, '_distal': 0.5}[suffix] * lengths[i]
            np.testing.assert_allclose(composed, medial @ matrix(along, 0.0, 0.0), rtol=0,
                                       atol=TOL, err_msg=f'{t.child_frame_id} at {key}')
    # The odometry moved: the test did not pass at the identity.
    last = of_transform(by_stamp[answered(graph)[-1]].transforms[0].transform)
    assert np.linalg.norm(last[:2, 2]) > 0.05
    assert 'Traceback' not in process.output()


# -- in-process: off by default, none, no tf2_msgs, refusals ------------------------

def tf_graph(graph_of, params):
    """
    Return a Graph of params whose probe records /tf (graph.messages['/tf']), matched.

    /tf is waited for only where it is broadcast (tf.enabled, tf2_msgs installed);
    elsewhere it is one of the Graph's ``unmatched`` topics.
    """
    broadcast = params.get('tf.enabled') and messages.TFMessage is not None
    return graph_of(params, subscribe={'/tf': (TFMessage, DEEP)}, name='tf_probe',
                    unmatched=() if broadcast else ('/tf',))


def exchange(graph, t):
    """Send a twist (taken) and a joint state at t; spin until its link2 twist arrives."""
    graph.twist((0.1, 0.0, 0.2), t)
    stamp = graph.joints([0.1, 0.2, 0.3], [0.0, 0.0, 0.0], t)
    assert graph.wait(stamp, ['link_twists/link2']), f'no answer at {t}'
    graph.spin_for(0.1)
    return stamp


def publishers_of_tf(graph):
    """Return how many publishers /tf has from the node under test."""
    return len(graph.endpoints('/tf'))


def test_tf_is_off_by_default(graph_of):
    params = {k: v for k, v in SNAKE.items() if not k.startswith('tf.')}
    h = tf_graph(graph_of, params)
    exchange(h, 1.0)
    assert publishers_of_tf(h) == 0 and h.messages['/tf'] == []


def test_tf_links_none_broadcasts_only_odom_to_beta(graph_of):
    h = tf_graph(graph_of, dict(SNAKE, **{'tf.links': 'none'}))
    stamp = exchange(h, 1.0)
    assert h.spin_until(lambda: h.messages['/tf'])
    transforms = h.messages['/tf'][-1].transforms
    assert [(t.header.frame_id, t.child_frame_id) for t in transforms] == [
        ('odom', 'robot1/body')]
    assert transforms[0].header.stamp == stamp


def test_tf_without_odometry_has_beta_as_root(graph_of):
    h = tf_graph(graph_of, dict(SNAKE, **{'odometry.enabled': False}))
    exchange(h, 1.0)
    assert h.spin_until(lambda: h.messages['/tf'])
    assert {t.header.frame_id for t in h.messages['/tf'][-1].transforms} == {'robot1/body'}
    assert len(h.messages['/tf'][-1].transforms) == 4


def test_tf_without_tf2_msgs_says_so_once_and_runs_on(graph_of, monkeypatch):
    monkeypatch.setattr(messages, 'TFMessage', None)
    h = tf_graph(graph_of, SNAKE)
    exchange(h, 1.0)   # the twists still arrive
    assert h.spin_until(lambda: h.probe.warnings('tf2_msgs'))
    lines = h.probe.warnings('tf2_msgs')
    assert len(lines) == 1 and '\n' not in lines[0], lines
    assert 'tf.enabled' in lines[0] and 'not broadcasting /tf' in lines[0]
    assert publishers_of_tf(h) == 0
    # A later parameter change does not repeat it.
    assert all(r.successful for r in h.set_parameters({'twist.timeout': 500.0}))
    exchange(h, 2.0)
    assert len(h.probe.warnings('tf2_msgs')) == 1


def test_tf_enabled_by_parameter_change(graph_of):
    params = {k: v for k, v in SNAKE.items() if not k.startswith('tf.')}
    h = tf_graph(graph_of, params)
    exchange(h, 1.0)
    assert h.messages['/tf'] == []
    result = h.set_parameters({'tf.enabled': True, 'tf.links': 'link3'})
    assert all(r.successful for r in result)
    stamp = exchange(h, 2.0)
    assert h.spin_until(lambda: h.messages['/tf'])
    assert [(t.child_frame_id, t.header.stamp) for t in h.messages['/tf'][-1].transforms] == [
        ('robot1/body', stamp), ('robot1/link3', stamp)]


@pytest.mark.parametrize('changes, words', [
    ({'tf.links': 'link9'}, ["tf.links = 'link9'", 'link1']),
    ({'tf.links': 7}, ['tf.links = 7', 'string']),
    ({'tf.enabled': 'yes'}, ["tf.enabled = 'yes'", 'true or false']),
    ({'chain.link_names': ['body', 'b', 'c', 'd'], 'frame_prefix': ''},
     ["'body'", 'frame id of beta']),
    ({'chain.link_names': ['odom', 'b', 'c', 'd'], 'frame_prefix': ''},
     ["'odom'", 'odometry.world_frame']),
])
def test_tf_parameter_refusals(changes, words):
    with pytest.raises(ValueError) as error:
        build_config(dict(SNAKE, **changes))
    assert all(w in str(error.value) for w in words), str(error.value)


def test_clashing_names_are_fine_with_tf_off():
    config = build_config(dict(SNAKE, **{'tf.enabled': False, 'frame_prefix': '',
                                         'chain.link_names': ['body', 'b', 'c', 'd']}))
    # Nothing is broadcast, so nothing clashes: no frame hangs under beta on /tf, and the
    # link 'body' and beta both keep the frame id they were given.
    assert not config.tf.enabled and config.tf_links_frames() == []
    links, beta = frame_ids(config)
    assert (links['body'], beta) == ('body', 'body')


# -- the per-message poses TF is built from ------------------------------------------

@pytest.mark.parametrize('seed', range(6))
def test_poses_in_beta_of_the_state_equal_the_batch_path(seed):
    """KinematicState.poses_in_beta (plain Python, one configuration) vs world.poses_in_beta."""
    from planar_kinematics.core import world
    rng = np.random.default_rng(seed)
    n_links = int(rng.integers(1, 9))
    fixed = bool(seed % 2)
    n_joints = n_links if fixed else n_links - 1
    names = [f'l{i}' for i in range(n_links)]
    kind = ['com_mean', 'centered', 'link'][seed % 3]
    params = {
        'chain.link_names': names,
        'chain.link_lengths': rng.uniform(0.2, 1.5, n_links).tolist(),
        'chain.link_masses': rng.uniform(0.5, 2.0, n_links).tolist(),
        'chain.joint_names': [f'j{k}' for k in range(n_joints)],
        'chain.joint_types': rng.choice(['revolute', 'prismatic'], n_joints).tolist(),
        'chain.base': 'fixed' if fixed else 'mobile',
        'chain.base_pose': rng.uniform(-1.0, 1.0, 3).tolist(),
        'body_frame.type': kind,
        'body_frame.link': names[int(rng.integers(n_links))] if kind == 'link' else '',
        'body_frame.point': str(rng.choice(['proximal', 'medial', 'distal'])),
        'body_frame.offset': rng.uniform(-0.5, 0.5, 3).tolist(),
    }
    body_frame = build_config(params).body_frame.frame
    for _ in range(5):
        r = rng.uniform(-3.0, 3.0, n_joints)
        expected = world.poses_in_beta(body_frame, r)
        got = body_frame.state(r.tolist(), [0.0] * n_joints).poses_in_beta()
        for point in range(3):
            g = np.array(got[point]).reshape(n_links, 3)
            e = np.asarray(expected[point])
            np.testing.assert_allclose(g[:, :2], e[:, :2], rtol=0, atol=1e-12)
            # The same rotation: angles equal modulo 2 pi.
            np.testing.assert_allclose(np.remainder(g[:, 2] - e[:, 2] + np.pi, 2 * np.pi),
                                       np.pi, rtol=0, atol=1e-12)


def test_a_non_finite_link_pose_drops_the_whole_update(graph_of, monkeypatch):
    """The reliability rule: TF numbers are checked before anything of the update is sent."""
    from planar_kinematics.core.state import KinematicState
    real = KinematicState.poses_in_beta
    calls = {'n': 0}

    def poisoned(state):
        calls['n'] += 1
        poses = real(state)
        if calls['n'] == 2:   # the second update: one pose angle is NaN
            poses.g[1] = (poses.g[1][0], poses.g[1][1], math.nan)
        return poses
    monkeypatch.setattr(KinematicState, 'poses_in_beta', poisoned)
    h = tf_graph(graph_of, SNAKE)
    first = exchange(h, 1.0)
    assert h.spin_until(lambda: len(h.messages['/tf']) == 1)
    # The poisoned update: no twist, no /tf, one warning naming the poses (the link
    # poses are read from the same poses in beta, and are checked first).
    bad = h.joints([0.2, 0.2, 0.3], [0.0, 0.0, 0.0], 1.5)
    assert h.spin_until(lambda: h.probe.warnings('non-finite world.links_beta'))
    h.spin_for(0.2)
    assert h.probe.outputs_at(bad, ['link_twists/link2']) == {}
    assert len(h.messages['/tf']) == 1 and h.messages['/tf'][0].transforms[0].header.stamp == first
    third = exchange(h, 2.0)
    assert h.spin_until(lambda: len(h.messages['/tf']) == 2)
    assert h.messages['/tf'][1].transforms[0].header.stamp == third
    assert all(math.isfinite(v) for t in h.messages['/tf'][1].transforms
               for v in (t.transform.translation.x, t.transform.rotation.z))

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
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from support.harness import harness_fixture, Probe, spin_for, spin_until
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


class TfListener:
    """A probe in the test process: publishes inputs, records /tf, link_poses/world, twists."""

    def __init__(self, context, params):
        self.params = params
        self.probe = Probe(context, name='tf_probe')
        node = self.probe.node
        self.tf, self.world, self.twists = [], [], []
        self.subscriptions = [
            node.create_subscription(TFMessage, '/tf', self.tf.append, DEEP),
            node.create_subscription(PoseArray, 'link_poses/world', self.world.append, DEEP),
            node.create_subscription(TwistStamped, 'link_twists/link2', self.twists.append,
                                     DEEP)]
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(node)

    def matched(self):
        """Return True when the node's endpoints are matched with the probe's."""
        return self.probe.matched(topics={}) and all(
            s.get_publisher_count() > 0 for s in self.subscriptions)

    def destroy(self):
        """Tear down the executor and the probe."""
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy()

    def run(self, process, stamps=8):
        """Send a twist and joint states with moving joints until `stamps` answers arrive."""
        assert spin_until(self.executor, lambda: self.matched() or not process.alive(), 20.0), \
            f'no match with the node:\n{process.output()}'
        assert process.alive(), process.output()
        joints = self.params['chain.joint_names']
        rng = np.random.default_rng(7)
        r_dot = rng.uniform(-1.0, 1.0, len(joints))
        deadline = time.monotonic() + 20.0
        k = 0
        while len(self.answered()) < stamps and time.monotonic() < deadline:
            t = 10.0 + k / 16.0
            self.probe.send_twist((0.3, -0.1, 0.4), t)
            r = np.array([0.4, 0.2, -0.7]) + (k / 16.0) * r_dot
            self.probe.send_joints(joints, r, r_dot, t)
            k += 1
            spin_for(self.executor, 0.05)
        spin_for(self.executor, 0.3)
        assert len(self.answered()) >= stamps, f'only {len(self.answered())} answers'

    def answered(self):
        """Return the stamps that have /tf, link_poses/world and a twist."""
        def keys(msgs, stamp_of):
            return {(s.sec, s.nanosec) for s in map(stamp_of, msgs)}
        tf = keys(self.tf, lambda m: m.transforms[0].header.stamp)
        world = keys(self.world, lambda m: m.header.stamp)
        twists = keys(self.twists, lambda m: m.header.stamp)
        return sorted(tf & world & twists)


@pytest.fixture
def listener(ros_context):
    """Return a factory of :class:`TfListener`; destroy them in teardown."""
    made = []

    def make(params):
        made.append(TfListener(ros_context, params))
        return made[-1]

    try:
        yield make
    finally:
        for listener in made:
            listener.destroy()


@pytest.mark.parametrize('use', sorted(USES))
def test_tf_from_another_process_composes_to_world_poses(node_process, listener, tmp_path,
                                                         use):
    params = USES[use]
    process = node_process('--ros-args', '--params-file',
                           write_params(tmp_path / 'params.yaml', params))
    tf = listener(params)
    tf.run(process)
    prefix, names = params['frame_prefix'], params['chain.link_names']
    lengths = params['chain.link_lengths']
    beta = prefix + 'body'
    if use == 'alone':
        children = {prefix + f'{n}{s}': (i, s) for i, n in enumerate(names)
                    for s in ('_proximal', '', '_distal')}
    else:
        children = {prefix + 'link1': (0, '')}
    by_stamp = {}
    for message in tf.tf:
        stamps = {(t.header.stamp.sec, t.header.stamp.nanosec) for t in message.transforms}
        assert len(stamps) == 1, 'one TFMessage, one stamp'
        by_stamp[stamps.pop()] = message
    world = {(m.header.stamp.sec, m.header.stamp.nanosec): m for m in tf.world}
    for key in tf.answered():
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
    last = of_transform(by_stamp[tf.answered()[-1]].transforms[0].transform)
    assert np.linalg.norm(last[:2, 2]) > 0.05
    assert 'Traceback' not in process.output()


# -- in-process: off by default, none, no tf2_msgs, refusals ------------------------

class Harness:
    """A KinematicsNode and a probe listening on /tf, on one executor."""

    def __init__(self, context, params):
        self.node = KinematicsNode(context=context, parameter_overrides=[
            Parameter(name, value=value) for name, value in params.items()])
        self.probe = Probe(context, ['link_twists/link2'], name='tf_probe')
        self.tf = []
        self.probe.node.create_subscription(TFMessage, '/tf', self.tf.append, DEEP)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.probe.node)
        self.joints = params['chain.joint_names']

    def exchange(self, t):
        """Send a twist and a joint state at t; spin until its twist arrives."""
        assert spin_until(self.executor, self.probe.matched)
        stamp = self.probe.send_twist((0.1, 0.0, 0.2), t)
        self.probe.send_joints(self.joints, [0.1, 0.2, 0.3], [0.0, 0.0, 0.0], t)
        assert spin_until(self.executor,
                          lambda: self.probe.outputs_at(stamp, ['link_twists/link2']))
        spin_for(self.executor, 0.1)
        return stamp

    def destroy(self):
        """Tear down."""
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy()
        self.node.destroy_node()


harness = harness_fixture(Harness)


def publishers_of_tf(h):
    """Return how many publishers /tf has from the node under test."""
    return len([i for i in h.probe.node.get_publishers_info_by_topic('/tf')
                if i.node_name == 'planar_kinematics'])


def test_tf_is_off_by_default(harness):
    params = {k: v for k, v in SNAKE.items() if not k.startswith('tf.')}
    h = harness(params)
    h.exchange(1.0)
    assert publishers_of_tf(h) == 0 and h.tf == []


def test_tf_links_none_broadcasts_only_odom_to_beta(harness):
    h = harness(dict(SNAKE, **{'tf.links': 'none'}))
    stamp = h.exchange(1.0)
    assert spin_until(h.executor, lambda: h.tf)
    transforms = h.tf[-1].transforms
    assert [(t.header.frame_id, t.child_frame_id) for t in transforms] == [
        ('odom', 'robot1/body')]
    assert transforms[0].header.stamp == stamp


def test_tf_without_odometry_has_beta_as_root(harness):
    h = harness(dict(SNAKE, **{'odometry.enabled': False}))
    h.exchange(1.0)
    assert spin_until(h.executor, lambda: h.tf)
    assert {t.header.frame_id for t in h.tf[-1].transforms} == {'robot1/body'}
    assert len(h.tf[-1].transforms) == 4


def test_tf_without_tf2_msgs_says_so_once_and_runs_on(harness, monkeypatch):
    monkeypatch.setattr(messages, 'TFMessage', None)
    h = harness(SNAKE)
    h.exchange(1.0)   # the twists still arrive
    assert spin_until(h.executor, lambda: h.probe.warnings('tf2_msgs'))
    lines = h.probe.warnings('tf2_msgs')
    assert len(lines) == 1 and '\n' not in lines[0], lines
    assert 'tf.enabled' in lines[0] and 'not broadcasting /tf' in lines[0]
    assert publishers_of_tf(h) == 0
    # A later parameter change does not repeat it.
    assert all(r.successful for r in h.node.set_parameters([
        Parameter('twist.timeout', value=500.0)]))
    h.exchange(2.0)
    assert len(h.probe.warnings('tf2_msgs')) == 1


def test_tf_enabled_by_parameter_change(harness):
    params = {k: v for k, v in SNAKE.items() if not k.startswith('tf.')}
    h = harness(params)
    h.exchange(1.0)
    assert h.tf == []
    result = h.node.set_parameters([Parameter('tf.enabled', value=True),
                                    Parameter('tf.links', value='link3')])
    assert all(r.successful for r in result)
    stamp = h.exchange(2.0)
    assert spin_until(h.executor, lambda: h.tf)
    assert [(t.child_frame_id, t.header.stamp) for t in h.tf[-1].transforms] == [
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


def test_a_non_finite_link_pose_drops_the_whole_update(harness, monkeypatch):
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
    h = harness(SNAKE)
    first = h.exchange(1.0)
    assert spin_until(h.executor, lambda: len(h.tf) == 1)
    # The poisoned update: no twist, no /tf, one warning naming the poses (the link
    # poses are read from the same poses in beta, and are checked first).
    bad = h.probe.send_joints(h.joints, [0.2, 0.2, 0.3], [0.0, 0.0, 0.0], 1.5)
    assert spin_until(h.executor, lambda: h.probe.warnings('non-finite world.links_beta'))
    spin_for(h.executor, 0.2)
    assert h.probe.outputs_at(bad, ['link_twists/link2']) == {}
    assert len(h.tf) == 1 and h.tf[0].transforms[0].header.stamp == first
    third = h.exchange(2.0)
    assert spin_until(h.executor, lambda: len(h.tf) == 2)
    assert h.tf[1].transforms[0].header.stamp == third
    assert all(math.isfinite(v) for t in h.tf[1].transforms
               for v in (t.transform.translation.x, t.transform.rotation.z))

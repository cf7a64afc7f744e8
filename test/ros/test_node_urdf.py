"""
The node with chain.description urdf: robot_description from a transient-local topic.

Another node plays robot_state_publisher: it publishes the URDF on
``robot_description`` (std_msgs/String, transient local, reliable, depth 1)
once, before or after the kinematics node starts.  The outputs are checked
against the core and finite differences of an equivalent parameter chain
(the lengths and masses written into the URDF, support.model's Model), with the
chain's joint values alpha = -q for the URDF's -z joint.
"""

import numpy as np
from planar_kinematics.ros.node import KinematicsNode
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from std_msgs.msg import String
from support.harness import Probe, spin_for, spin_until
from support.model import model
from support.oracles import check_outputs
from support.urdf_builders import joint as _joint, LENGTHS, link as _link, MASSES, snake

pytestmark = pytest.mark.ros

LATCHED = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                     reliability=QoSReliabilityPolicy.RELIABLE,
                     durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
AXES = ['0 0 1', '0 0 -1', '0 0 1', '0 0 1']
SIGNS = np.array([1.0, -1.0, 1.0, 1.0])
NODE_PARAMS = {'chain.description': 'urdf', 'publish.frames': ['medial', 'distal']}


def _equivalent(prefix='snake/', lengths=LENGTHS):
    """Return the chain.* parameters the URDF stands for (numbers as written into it)."""
    N = len(lengths)
    return {**NODE_PARAMS,
            'chain.link_names': [f'{prefix}link_{i + 1}' for i in range(N)],
            'chain.link_lengths': list(lengths), 'chain.link_masses': MASSES[:N],
            'chain.joint_names': [f'{prefix}joint_{k + 1}' for k in range(N - 1)]}


class Description:
    """A robot_state_publisher stand-in: publishes robot_description, latched."""

    def __init__(self, context):
        self.node = rclpy.create_node('description_publisher', context=context,
                                      start_parameter_services=False)
        self.publisher = self.node.create_publisher(String, 'robot_description', LATCHED)

    def publish(self, text):
        """Publish one robot_description."""
        self.publisher.publish(String(data=text))


class Graph:
    """Kinematics node, probe and description publisher in one executor."""

    def __init__(self, context):
        self.context = context
        self.executor = SingleThreadedExecutor(context=context)
        self.description = Description(context)
        self.executor.add_node(self.description.node)
        self.node = None
        self.probe = None

    def start(self, params=NODE_PARAMS):
        self.node = KinematicsNode(context=self.context, parameter_overrides=[
            Parameter(name, value=value) for name, value in params.items()])
        self.executor.add_node(self.node)

    def listen(self, params):
        self.model = model(params)
        if self.probe is None:
            self.probe = Probe(self.context, self.model.topics())
            self.executor.add_node(self.probe.node)
        else:
            self.probe.listen(self.model.topics())
        topics = self.model.topics()
        assert spin_until(self.executor, lambda: self.probe.matched(topics, twist=True)), \
            'node and probe did not match'

    def configured(self, names):
        return (self.node._config is not None
                and list(self.node._config.chain.link_names) == list(names))

    def step(self, q, q_dot, xi, stamp):
        """Send URDF joint values; check the outputs against the equivalent chain."""
        self.probe.send_twist(xi, stamp)
        spin_until(self.executor, lambda: self.node._pipeline.inputs.xi_time == stamp)
        sent = self.probe.send_joints(self.model.joint_names, q, q_dot, stamp)
        topics = self.model.topics()
        spin_until(self.executor,
                   lambda: len(self.probe.outputs_at(sent, topics)) == len(topics))
        outputs = self.probe.outputs_at(sent, topics)
        signs = SIGNS[:len(q)]
        check_outputs(self.model, outputs, signs * np.array(q), signs * np.array(q_dot), xi,
                      sent)

    def destroy(self):
        self.executor.shutdown(timeout_sec=1.0)
        for node in (self.node, self.description.node):
            if node is not None:
                node.destroy_node()
        if self.probe is not None:
            self.probe.destroy()


@pytest.fixture
def graph(ros_context):
    g = Graph(ros_context)
    try:
        yield g
    finally:
        g.destroy()


Q = [0.3, -0.6, 0.2, 0.9]
Q_DOT = [0.5, 1.0, -0.4, 0.2]
XI = [0.2, -0.1, 0.3]


def test_description_published_before_the_node_starts(graph):
    graph.description.publish(snake(axes=AXES))
    spin_for(graph.executor, 0.2)
    graph.start()
    params = _equivalent()
    assert spin_until(graph.executor, lambda: graph.configured(params['chain.link_names']))
    graph.listen(params)
    graph.step(Q, Q_DOT, XI, 10.0)


def test_description_published_after_the_node_starts_then_changed_then_refused(graph):
    graph.start()
    spin_for(graph.executor, 0.3)
    assert graph.node._config is None   # waiting, not failing
    graph.description.publish(snake(axes=AXES))
    params = _equivalent()
    assert spin_until(graph.executor, lambda: graph.configured(params['chain.link_names']))
    graph.listen(params)
    graph.step(Q, Q_DOT, XI, 10.0)
    # A new description (another robot, other lengths, no prefix) replaces the chain.
    lengths = [0.4, 0.3, 0.5]
    graph.description.publish(snake(prefix='', lengths=lengths, axes=AXES[:2]))
    params = _equivalent('', lengths)
    assert spin_until(graph.executor, lambda: graph.configured(params['chain.link_names']))
    graph.listen(params)
    graph.step(Q[:2], Q_DOT[:2], XI, 11.0)
    # A refused one (a branch) keeps that chain, with one warning naming the link.
    graph.description.publish(snake(prefix='', lengths=lengths, axes=AXES[:2], extra=_link(
        'fin', 0.1) + _joint('fin_joint', 'link_2', 'fin', 0.1)))
    assert spin_until(graph.executor, lambda: graph.probe.warnings('robot_description refused'))
    spin_for(graph.executor, 0.2)
    warnings = graph.probe.warnings('robot_description refused')
    assert len(warnings) == 1 and "link 'link_2' branches" in warnings[0], warnings
    assert 'keeping the previous chain' in warnings[0]
    graph.step(Q[:2], Q_DOT[:2], XI, 12.0)


def test_joint_states_before_any_description_are_ignored_with_a_warning(graph):
    graph.start()
    probe = Probe(graph.context)
    graph.probe = probe
    graph.executor.add_node(probe.node)
    assert spin_until(graph.executor, lambda: probe.joint_pub.get_subscription_count() > 0)
    probe.send_joints(['snake/joint_1'], [0.1], [0.0], 1.0)
    assert spin_until(graph.executor, lambda: probe.warnings('waiting for robot_description'))


def test_parameter_wins_over_the_topic(graph):
    lengths = [0.4, 0.3, 0.5]
    graph.description.publish(snake(axes=AXES))
    graph.start({**NODE_PARAMS, 'robot_description': snake(prefix='arm_', lengths=lengths,
                                                           axes=AXES[:2])})
    params = _equivalent('arm_', lengths)
    assert graph.configured(params['chain.link_names'])
    spin_for(graph.executor, 0.3)   # the latched topic arrives and is not used
    assert graph.configured(params['chain.link_names'])
    graph.listen(params)
    graph.step(Q[:2], Q_DOT[:2], XI, 10.0)


def merged_snake():
    """
    Return snake(axes=AXES) as a KDL-style description with a camera module.

    A dummy root fixed 0.05 m behind snake/link_1 (kdl_dummy_root_to_tail) and a
    0.2 kg camera module fixed 0.1 m along snake/link_2, joint_2 0.15 m further:
    robot_state_publisher takes it, and so must the node.
    """
    text = snake(axes=AXES)
    joint_2 = _joint('snake/joint_2', 'snake/link_2', 'snake/link_3', LENGTHS[1], 'revolute',
                     AXES[1])
    assert joint_2 in text
    text = text.replace(joint_2, _link('snake/camera_module', 0.1, 0.2)
                        + _joint('snake/cam_mount', 'snake/link_2', 'snake/camera_module', 0.1,
                                 'fixed', None)
                        + _joint('snake/joint_2', 'snake/camera_module', 'snake/link_3', 0.15,
                                 'revolute', AXES[1]))
    return text.replace('<robot name="snake">', '<robot name="snake"><link name="snake/'
                        'kdl_dummy_root"/>' + _joint('snake/kdl_dummy_root_to_tail',
                                                     'snake/kdl_dummy_root', 'snake/link_1',
                                                     0.05, 'fixed', None))


def test_fixed_joints_in_the_description_merge_into_chain_links(graph):
    graph.description.publish(merged_snake())
    graph.start()
    params = _equivalent()
    # The numbers as written: link 1 from the dummy's frame, link 2 with the camera module.
    params['chain.link_names'][0] = 'snake/kdl_dummy_root'
    params['chain.link_lengths'][0] = 0.05 + LENGTHS[0]
    params['chain.link_masses'][1] = MASSES[1] + 0.2
    assert spin_until(graph.executor, lambda: graph.configured(params['chain.link_names']))
    graph.listen(params)
    graph.step(Q, Q_DOT, XI, 10.0)


def test_a_published_urdf_frame_twist_has_all_six_components_as_pinocchio(graph):
    """
    A published SCARA (guoziA's): its quill and link_twists/<URDF link> on the wire.

    The quill slides link4 along the axis, so its twist has linear.z; every
    URDF frame's twist equals pinocchio's LOCAL frame velocity.  link4 has no
    geometry: its unknown length is said once at INFO, naming chain.end_link_length.
    """
    from pathlib import Path
    from support import urdf_oracle
    path = Path(__file__).resolve().parents[1] / 'data' / 'urdf' / 'guozia_scara.urdf'
    data = path.read_bytes()
    links = ['link1', 'link2', 'link4']
    topics = [f'link_twists/{name}' for name in links]
    graph.probe = Probe(graph.context, topics)   # first: it hears the start-up INFO line
    graph.executor.add_node(graph.probe.node)
    spin_for(graph.executor, 0.2)
    graph.description.publish(data.decode('utf-8'))
    graph.start({'chain.description': 'urdf', 'chain.base': 'fixed',
                 'publish.frames': ['proximal'], 'body_frame.type': 'link',
                 'body_frame.link': 'link1', 'body_frame.point': 'proximal'})
    assert spin_until(graph.executor, lambda: graph.configured(links))
    assert spin_until(graph.executor, lambda: graph.probe.matched(topics, twist=False))
    model = urdf_oracle.model(data, False)
    names = urdf_oracle.movable_joints(model)
    q = dict(zip(names, [0.4, -0.7, -0.05, 1.1]))
    v = dict(zip(names, [0.3, -1.2, 0.02, 0.8]))
    sent = graph.probe.send_joints(names, [q[n] for n in names], [v[n] for n in names], 5.0)
    assert spin_until(graph.executor,
                      lambda: len(graph.probe.outputs_at(sent, topics)) == len(topics))
    expected = urdf_oracle.frame_velocities(model, q, v, links)
    for topic, msg in graph.probe.outputs_at(sent, topics).items():
        name = topic.split('/', 1)[1]
        assert msg.header.frame_id == name
        t = msg.twist
        got = [t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z]
        assert np.allclose(got, expected[name], rtol=0.0, atol=1e-9), (name, got)
    # The quill moves link4 along the axis: linear.z is its rate.
    assert abs(expected['link4'][2]) > 1e-3
    assert spin_until(graph.executor, lambda: any(
        'chain.end_link_length' in log.msg for log in graph.probe.logs))
    infos = [log.msg for log in graph.probe.logs if 'chain.end_link_length' in log.msg
             and log.name == graph.node.get_logger().name]
    assert len(infos) == 1 and "link 'link4' (the last) has no length" in infos[0], infos

"""
The node with chain.description urdf: robot_description from a transient-local topic.

The probe plays robot_state_publisher (Graph.describe): it publishes the URDF on
``robot_description`` (std_msgs/String, transient local, reliable, depth 1)
once, before or after the kinematics node starts.  The outputs are checked
against the core and finite differences of an equivalent parameter chain
(the lengths and masses written into the URDF, support.model's Model), with the
chain's joint values alpha = -q for the URDF's -z joint.  Which chain the node
serves is read from the ROS graph: the link_twists/... topics it publishes.
"""

import numpy as np
import pytest
from support.harness import NODE_NAME
from support.model import model
from support.oracles import check_outputs
from support.urdf_builders import joint as _joint, LENGTHS, link as _link, MASSES, snake

pytestmark = pytest.mark.ros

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


def published(graph):
    """Return the topics the node publishes, as the ROS graph has them (relative names)."""
    if NODE_NAME not in graph.probe.node.get_node_names():
        return set()
    return {name[1:] for name, _ in graph.probe.node.get_publisher_names_and_types_by_node(
        NODE_NAME, '/')}


def configured(graph, topics):
    """Return True when the node publishes the link twists of these topics and no others."""
    return {t for t in published(graph) if t.startswith('link_twists/')} == {
        t for t in topics if t.startswith('link_twists/')}


def step(graph, q, q_dot, xi, stamp):
    """Send URDF joint values; check the outputs against the equivalent chain (graph.use)."""
    graph.twist(xi, stamp)
    sent = graph.joints(q, q_dot, stamp)
    outputs = graph.wait(sent)
    signs = SIGNS[:len(q)]
    check_outputs(graph.model, outputs, signs * np.array(q), signs * np.array(q_dot), xi, sent)


@pytest.fixture
def graph(graph_of):
    """Return a Graph without its node: each test starts it (graph.start) when due."""
    return graph_of(start=False)


Q = [0.3, -0.6, 0.2, 0.9]
Q_DOT = [0.5, 1.0, -0.4, 0.2]
XI = [0.2, -0.1, 0.3]


def test_description_published_before_the_node_starts(graph):
    graph.describe(snake(axes=AXES))
    graph.spin_for(0.2)
    graph.start(NODE_PARAMS)
    params = _equivalent()
    assert graph.spin_until(lambda: configured(graph, model(params).topics()))
    graph.use(params)
    step(graph, Q, Q_DOT, XI, 10.0)


def test_description_published_after_the_node_starts_then_changed_then_refused(graph):
    graph.start(NODE_PARAMS)
    # Waiting, not failing: the node is up and publishes no link twist yet.
    assert graph.spin_until(lambda: 'rosout' in published(graph))
    graph.spin_for(0.3)
    assert configured(graph, []), published(graph)
    graph.describe(snake(axes=AXES))
    params = _equivalent()
    assert graph.spin_until(lambda: configured(graph, model(params).topics()))
    graph.use(params)
    step(graph, Q, Q_DOT, XI, 10.0)
    # A new description (another robot, other lengths, no prefix) replaces the chain.
    lengths = [0.4, 0.3, 0.5]
    graph.describe(snake(prefix='', lengths=lengths, axes=AXES[:2]))
    params = _equivalent('', lengths)
    assert graph.spin_until(lambda: configured(graph, model(params).topics()))
    graph.use(params)
    step(graph, Q[:2], Q_DOT[:2], XI, 11.0)
    # A refused one (a branch) keeps that chain, with one warning naming the link.
    graph.describe(snake(prefix='', lengths=lengths, axes=AXES[:2], extra=_link(
        'fin', 0.1) + _joint('fin_joint', 'link_2', 'fin', 0.1)))
    assert graph.spin_until(lambda: graph.probe.warnings('robot_description refused'))
    graph.spin_for(0.2)
    warnings = graph.probe.warnings('robot_description refused')
    assert len(warnings) == 1 and "link 'link_2' branches" in warnings[0], warnings
    assert 'keeping the previous chain' in warnings[0]
    step(graph, Q[:2], Q_DOT[:2], XI, 12.0)


def test_joint_states_before_any_description_are_ignored_with_a_warning(graph):
    graph.start(NODE_PARAMS)
    probe = graph.probe
    assert graph.spin_until(lambda: probe.joint_pub.get_subscription_count() > 0)
    probe.send_joints(['snake/joint_1'], [0.1], [0.0], 1.0)
    assert graph.spin_until(lambda: probe.warnings('waiting for robot_description'))


def test_parameter_wins_over_the_topic(graph):
    lengths = [0.4, 0.3, 0.5]
    graph.describe(snake(axes=AXES))
    graph.start({**NODE_PARAMS, 'robot_description': snake(prefix='arm_', lengths=lengths,
                                                           axes=AXES[:2])})
    params = _equivalent('arm_', lengths)
    assert graph.spin_until(lambda: configured(graph, model(params).topics()))
    graph.spin_for(0.3)   # the latched topic arrives and is not used
    assert configured(graph, model(params).topics()), published(graph)
    graph.use(params)
    step(graph, Q[:2], Q_DOT[:2], XI, 10.0)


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
    graph.describe(merged_snake())
    graph.start(NODE_PARAMS)
    params = _equivalent()
    # The numbers as written: link 1 from the dummy's frame, link 2 with the camera module.
    params['chain.link_names'][0] = 'snake/kdl_dummy_root'
    params['chain.link_lengths'][0] = 0.05 + LENGTHS[0]
    params['chain.link_masses'][1] = MASSES[1] + 0.2
    assert graph.spin_until(lambda: configured(graph, model(params).topics()))
    graph.use(params)
    step(graph, Q, Q_DOT, XI, 10.0)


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
    graph.probe.listen(topics)   # before the node: it hears the start-up INFO line
    graph.spin_for(0.2)
    graph.describe(data.decode('utf-8'))
    graph.start({'chain.description': 'urdf', 'chain.base': 'fixed',
                 'publish.frames': ['proximal'], 'body_frame.type': 'link',
                 'body_frame.link': 'link1', 'body_frame.point': 'proximal'})
    assert graph.spin_until(lambda: configured(graph, topics))
    assert graph.spin_until(lambda: graph.probe.matched(topics, twist=False))
    model = urdf_oracle.model(data, False)
    names = urdf_oracle.movable_joints(model)
    q = dict(zip(names, [0.4, -0.7, -0.05, 1.1]))
    v = dict(zip(names, [0.3, -1.2, 0.02, 0.8]))
    sent = graph.probe.send_joints(names, [q[n] for n in names], [v[n] for n in names], 5.0)
    assert len(graph.wait(sent, topics)) == len(topics)
    expected = urdf_oracle.frame_velocities(model, q, v, links)
    for topic, msg in graph.probe.outputs_at(sent, topics).items():
        name = topic.split('/', 1)[1]
        assert msg.header.frame_id == name
        t = msg.twist
        got = [t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z]
        assert np.allclose(got, expected[name], rtol=0.0, atol=1e-9), (name, got)
    # The quill moves link4 along the axis: linear.z is its rate.
    assert abs(expected['link4'][2]) > 1e-3
    assert graph.spin_until(lambda: any(
        'chain.end_link_length' in log.msg for log in graph.probe.logs))
    infos = [log.msg for log in graph.probe.logs if 'chain.end_link_length' in log.msg
             and log.name == graph.node.get_logger().name]
    assert len(infos) == 1 and "link 'link4' (the last) has no length" in infos[0], infos

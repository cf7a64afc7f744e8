"""
The message builders of planar_kinematics.ros.messages, without a running graph.

Layouts (frame ids, slots, dimensions) are checked against what the README
and the issue say; numbers against closed forms written here (a rotation by
theta about z is the quaternion (0, 0, sin theta/2, cos theta/2)).
"""

import math

from builtin_interfaces.msg import Time
import numpy as np
from planar_kinematics.core.chain import LinkFrames
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.ros import messages
import pytest
from visualization_msgs.msg import Marker

THREE = {
    'chain.link_names': ['a', 'b', 'c'],
    'chain.link_lengths': [1.0, 2.0, 3.0],
    'chain.joint_names': ['j1', 'j2'],
    'frame_prefix': 'r1/',
    'body_frame.name': 'beta',
}
STAMP = Time(sec=12, nanosec=500)


def config(**changes):
    """Return the Config of THREE with dotted-name changes."""
    return build_config(dict(THREE, **{k.replace('__', '.'): v for k, v in changes.items()}))


def poses(n=3):
    """Return LinkFrames of distinct (N, 3) poses: point k, link i -> (k + i, -i, 0.1 (k+1))."""
    return LinkFrames(*(np.array([[k + i, -i, 0.1 * (k + 1) + 0.2 * i] for i in range(n)])
                        for k in range(3)))


def quaternion_of(theta):
    """Return (x, y, z, w) of a rotation by theta about z."""
    return (0.0, 0.0, math.sin(theta / 2.0), math.cos(theta / 2.0))


def test_set_pose_transform_twist():
    pose = messages.pose_array('f', 1).poses[0]
    messages.set_pose(pose, (1.5, -2.0, 3.0))
    assert (pose.position.x, pose.position.y, pose.position.z) == (1.5, -2.0, 0.0)
    o = pose.orientation
    assert (o.x, o.y, o.z, o.w) == pytest.approx(quaternion_of(3.0), abs=1e-15)
    transform = messages.aggregate_message(config()).points[0].transforms[0]
    messages.set_transform(transform, (0.5, 0.25, -1.0))
    r = transform.rotation
    assert (transform.translation.x, transform.translation.y) == (0.5, 0.25)
    assert (r.x, r.y, r.z, r.w) == pytest.approx(quaternion_of(-1.0), abs=1e-15)


def test_twist_stamped_and_odometry():
    c = config(odometry__enabled=True, odometry__world_frame='world')
    odom = messages.odometry_message(c)
    assert (odom.header.frame_id, odom.child_frame_id) == ('world', 'r1/beta')
    messages.fill_odometry(odom, STAMP, (1.0, 2.0, 0.5), (0.1, 0.2, 0.3))
    assert odom.header.stamp == STAMP
    assert (odom.pose.pose.position.x, odom.pose.pose.position.y) == (1.0, 2.0)
    t = odom.twist.twist
    assert (t.linear.x, t.linear.y, t.angular.z, t.linear.z) == (0.1, 0.2, 0.3, 0.0)


def test_markers_layout():
    array = messages.markers(config(), 'r1/beta').markers
    assert array[0].action == Marker.DELETEALL
    cubes = [m for m in array if m.type == Marker.CUBE]
    assert [(m.ns, m.id, m.scale.x) for m in cubes] == [('links', 0, 1.0), ('links', 1, 2.0),
                                                        ('links', 2, 3.0)]
    width = messages.MARKER_WIDTH * 2.0   # per metre of the mean length
    assert all((m.scale.y, m.scale.z) == (width, width) and m.frame_locked for m in cubes)
    arrow = array[-1]
    assert (arrow.ns, arrow.id, arrow.type) == ('body_frame', 0, Marker.ARROW)
    assert {m.header.frame_id for m in array} == {'r1/beta'}
    message = messages.MarkerArray(markers=array)
    messages.fill_markers(message, STAMP, [(0.0, 1.0, 0.0), (2.0, 0.0, 0.5), (4.0, 0.0, 1.0)])
    assert message.markers[2].pose.position.x == 2.0
    assert all(m.header.stamp == STAMP for m in message.markers)
    messages.markers_published(message)
    assert message.markers[0].type == Marker.CUBE and len(message.markers) == 4
    messages.markers_published(message)   # only the first array clears
    assert len(message.markers) == 4


def test_jacobian_layout():
    message = messages.jacobian_message(['xi_b.v_x', 'xi_b.v_y', 'xi_b.omega', 'j1', 'j2'])
    rows, columns = message.layout.dim
    assert (rows.label, rows.size, rows.stride) == ('rows:v_x,v_y,omega', 3, 15)
    assert (columns.label, columns.size, columns.stride) == (
        'columns:xi_b.v_x,xi_b.v_y,xi_b.omega,j1,j2', 5, 5)


def test_world_messages_follow_the_config():
    found, jacobians = messages.world_messages(config())
    assert found == {} and jacobians == []
    c = config(odometry__enabled=True, publish__link_poses=True, publish__markers=True,
               publish__jacobians=True)
    found, jacobians = messages.world_messages(c)
    assert sorted(found) == ['jacobians/a', 'jacobians/b', 'jacobians/body_frame',
                             'jacobians/c', 'link_poses', 'link_poses/world', 'markers', 'odom']
    assert found['link_poses'].header.frame_id == 'r1/beta'
    assert found['link_poses/world'].header.frame_id == 'odom'
    assert jacobians[-1] == ('jacobians/body_frame', None, None)


def test_aggregate_slots_and_fill():
    c = config(publish__frames=['medial', 'distal'])
    message = messages.aggregate_message(c)
    assert message.joint_names == ['r1/a', 'r1/b', 'r1/c', 'r1/a_distal', 'r1/b_distal',
                                   'r1/c_distal', 'r1/beta']
    slots = [(1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (2, 2)]
    links = LinkFrames(None, [(1.0, 0, 0), (2.0, 0, 0), (3.0, 0, 0)],
                       [(4.0, 0, 0), (5.0, 0, 0), (6.0, 0, 0)])
    messages.fill_aggregate(message, STAMP, slots, poses(), links, (7.0, 0.0, 0.5))
    point = message.points[0]
    assert [t.translation.x for t in point.transforms] == [1, 2, 3, 2, 3, 4, 0]
    assert [v.linear.x for v in point.velocities] == [1, 2, 3, 4, 5, 6, 7]
    assert point.transforms[-1].rotation.w == 1.0 and point.velocities[-1].angular.z == 0.5


@pytest.mark.skipif(messages.TFMessage is None, reason='tf2_msgs is not installed')
class TestTf:
    """tf_output / fill_tf: which transforms, their frame ids and numbers."""

    def test_all_links_with_odometry(self):
        c = config(tf__enabled=True, odometry__enabled=True,
                   publish__frames=['proximal', 'medial'])
        output = messages.tf_output(c)
        assert (output.odom.header.frame_id, output.odom.child_frame_id) == ('odom', 'r1/beta')
        assert [(t.header.frame_id, t.child_frame_id, k, i) for t, k, i, _ in output.links] == [
            ('r1/beta', 'r1/a_proximal', 0, 0), ('r1/beta', 'r1/b_proximal', 0, 1),
            ('r1/beta', 'r1/c_proximal', 0, 2), ('r1/beta', 'r1/a', 1, 0),
            ('r1/beta', 'r1/b', 1, 1), ('r1/beta', 'r1/c', 1, 2)]
        message = messages.fill_tf(output, STAMP, (3.0, 4.0, 0.25), poses())
        assert len(message.transforms) == 7
        assert all(t.header.stamp == STAMP for t in message.transforms)
        odom = message.transforms[0].transform
        assert (odom.translation.x, odom.translation.y, odom.rotation.z) == (
            3.0, 4.0, pytest.approx(math.sin(0.125)))
        b_medial = message.transforms[5].transform   # point 1, link 1: (2, -1, 0.4)
        assert (b_medial.translation.x, b_medial.translation.y) == (2.0, -1.0)
        assert b_medial.rotation.w == pytest.approx(math.cos(0.2))

    def test_skipped_odometry_leaves_odom_out(self):
        output = messages.tf_output(config(tf__enabled=True, odometry__enabled=True))
        message = messages.fill_tf(output, STAMP, None, poses())
        assert [t.child_frame_id for t in message.transforms] == ['r1/a', 'r1/b', 'r1/c']

    def test_one_link_for_robot_state_publisher(self):
        c = config(tf__enabled=True, tf__links='c', publish__frames=['distal'])
        output = messages.tf_output(c)
        assert output.odom is None
        assert [(t.child_frame_id, k, i) for t, k, i, _ in output.links] == [('r1/c', 1, 2)]

    def test_none_and_off(self):
        output = messages.tf_output(config(tf__enabled=True, tf__links='none'))
        assert output.odom is None and output.links == []
        assert messages.fill_tf(output, STAMP, None, poses()) is None
        assert messages.tf_output(config()).links == []   # tf.enabled false

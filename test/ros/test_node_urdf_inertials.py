"""
kinematics_node on a URDF with centre-of-mass offsets and a leaf battery, floating model.

In-process, as test_node_models.py.  The expected twists come from pinocchio's CRBA
on the same URDF (support/com_offset_urdf.py;
test/pipeline/description/test_urdf_inertials.py holds the models to it): A =
M_xixi^-1 M_xir, carried to the body frame by the notes' eq. (2.63).
"""

import numpy as np
from planar_kinematics.locomotion.connection import connection_in_body_frame
from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from std_msgs.msg import Float64MultiArray
from support.com_offset_urdf import pinocchio_locked_inertia, URDF
from support.harness import spin_until, stamp_msg

pytest.importorskip('pinocchio')

pytestmark = pytest.mark.ros


def test_node_publishes_the_twists_pinocchios_connection_predicts(graph_of):
    params = dict(URDF, **{'publish.connection': True})
    graph = graph_of(params, ['body_frame/twist'])
    node, probe, executor = graph.node, graph.probe, graph.executor
    got = []
    probe.node.create_subscription(Float64MultiArray, 'connection', got.append, 10)
    assert spin_until(executor, lambda: probe.matched(twist=False)
                      and node.count_subscribers('connection'))
    config = build_config(params)
    r, r_dot = np.array([0.8, -1.3]), np.array([0.5, 1.1])
    signs = np.array(config.description.joint_signs)
    # JointState carries the URDF's q: joint_2 turns about -z, q = -alpha.
    probe.send_joints(list(config.chain.joint_names), signs * r, signs * r_dot,
                      stamp_msg(2.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'] and got)
    M = pinocchio_locked_inertia(URDF['robot_description'], config, r)
    A_beta = connection_in_body_frame(config.body_frame.frame, r,
                                      np.linalg.solve(M[:3, :3], M[:3, 3:]))
    np.testing.assert_allclose(np.reshape(got[0].data, (3, 2)), A_beta, atol=1e-12)
    twist = probe.received['body_frame/twist'][0].twist
    np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.angular.z],
                               -A_beta @ r_dot, atol=1e-12)

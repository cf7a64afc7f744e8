"""
kinematics_node with body_frame.type principal_axes: an undefined shape publishes nothing.

In-process, as test_node_models.py: a chain curled into a regular hexagon has an
isotropic second moment, so the virtual chassis has no orientation there.  With
odometry and TF on, that message gives no twist and no /tf, a throttled
warning, and a ``dropped: undefined_frame`` count on /diagnostics; the next
shape publishes finite twists and transforms again.
"""

import math

import numpy as np
import pytest
from support.harness import spin_for, spin_until, stamp_msg
from tf2_msgs.msg import TFMessage

pytestmark = pytest.mark.ros

HEXAGON = {
    'chain.link_names': [f'l{i}' for i in range(6)], 'chain.link_lengths': [1.0] * 6,
    'chain.joint_names': [f'j{i}' for i in range(5)], 'chain.base_link': 'l2',
    'body_frame.type': 'principal_axes', 'twist.source': 'connection',
    'odometry.enabled': True, 'tf.enabled': True, 'diagnostics.enabled': True,
}


def test_an_undefined_shape_warns_publishes_nothing_and_is_counted(graph_of):
    graph = graph_of(HEXAGON, ['body_frame/twist'], model=False,
                     subscribe={'/tf': (TFMessage, 100)})
    probe, executor = graph.probe, graph.executor
    got = {'tf': graph.messages['/tf']}

    def stamps(messages):
        return {(t.header.stamp.sec, t.header.stamp.nanosec)
                for m in messages for t in getattr(m, 'transforms', [m])}

    names = HEXAGON['chain.joint_names']
    first = probe.send_joints(names, [0.4] * 5, [0.1] * 5, stamp_msg(1.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'] and got['tf'])
    hexagon = probe.send_joints(names, [2 * math.pi / 6] * 5, [0.1] * 5, stamp_msg(1.5))
    assert spin_until(executor, lambda: probe.warnings('principal_axes is undefined',
                                                       'isotropic'))
    fine = probe.send_joints(names, [0.5] * 5, [0.1] * 5, stamp_msg(2.0))
    assert spin_until(executor, lambda: len(probe.received['body_frame/twist']) == 2)
    spin_for(executor, 0.2)
    key = (hexagon.sec, hexagon.nanosec)
    assert [m.header.stamp for m in probe.received['body_frame/twist']] == [first, fine]
    assert key not in stamps(got['tf']) and (fine.sec, fine.nanosec) in stamps(got['tf'])
    for message in got['tf']:
        for t in message.transforms:
            values = [t.transform.translation.x, t.transform.translation.y,
                      t.transform.rotation.z, t.transform.rotation.w]
            assert np.all(np.isfinite(values))
    twist = probe.received['body_frame/twist'][1].twist
    assert np.all(np.isfinite([twist.linear.x, twist.linear.y, twist.angular.z]))
    values = graph.wait_diagnostics()   # a report after the three: the count is final
    assert values['dropped: undefined_frame'] == '1', values

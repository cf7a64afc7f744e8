"""
kinematics_node with physics.model table: sysplotter's granular swimmer, off-grid shapes.

In-process, as test_node_models.py.  The reference twist is GeometricSystemPlotter's
four_way_symmetry run in Octave (test/data/README.md).
"""

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from support.granular import GRANULAR, NAMES, reference_rows
from support.harness import RELIABLE, spin_until, stamp_msg

pytestmark = pytest.mark.ros

PARAMS = dict(GRANULAR, **{'physics.table_symmetry': 'three_link'})


def test_the_node_publishes_sysplotters_twist_and_drops_shapes_off_the_grid(graph_of):
    _, a1, a2, adot1, adot2, *reference = reference_rows(2)[10]   # 3link, a random shape
    graph = graph_of(PARAMS, ['body_frame/twist'])
    probe, executor = graph.probe, graph.executor
    diagnostics = []
    probe.node.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, RELIABLE)
    assert spin_until(executor, lambda: probe.matched(twist=False))
    probe.send_joints(NAMES, [2.7, 0.0], [0.3, -0.2], stamp_msg(1.0))     # off the grid
    stamp = probe.send_joints(NAMES, [a1, a2], [adot1, adot2], stamp_msg(2.0))
    assert spin_until(executor, lambda: probe.received['body_frame/twist'])
    assert [m.header.stamp for m in probe.received['body_frame/twist']] == [stamp]
    twist = probe.received['body_frame/twist'][0].twist
    np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.angular.z],
                               reference[6:], rtol=0.0, atol=1e-9)
    assert spin_until(executor, lambda: probe.warnings(
        'shape r = [2.7, 0] is outside the grid of physics.connection_table'))

    assert spin_until(executor, lambda: diagnostics, timeout=4.0)
    assert spin_until(executor, lambda: {'dropped': '1', 'dropped: outside_grid': '1'}.items()
                      <= {(v.key, v.value) for v in diagnostics[-1].status[0].values},
                      timeout=4.0)

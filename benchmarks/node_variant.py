"""
kinematics_node on another rclpy executor, for benchmarks/node_cost.py's alternatives.

``python benchmarks/node_variant.py single --ros-args ...`` runs the node as
``kinematics_node`` does but spun by ``SingleThreadedExecutor`` (``multi``:
``MultiThreadedExecutor``) instead of the EventsExecutor.
"""

import sys

from planar_kinematics.ros import node, runtime
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor

EXECUTORS = {'single': SingleThreadedExecutor, 'multi': MultiThreadedExecutor}


def main():
    """Swap the executor the node's spin() builds, then run the node's main."""
    runtime.EventsExecutor = EXECUTORS[sys.argv.pop(1)]
    return node.main()


if __name__ == '__main__':
    sys.exit(main())

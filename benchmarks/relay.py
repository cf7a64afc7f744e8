"""
A naive zero-compute relay: the baseline that benchmarks/node_cost.py compares with.

It subscribes to the same inputs as kinematics_node, reads the same params file
for its topic names, and answers each JointState with a fresh, all-zero
TwistStamped on every output topic, on rclpy's default SingleThreadedExecutor.
Run: ``python benchmarks/relay.py --ros-args --params-file PARAMS.yaml``.

With ``--floor`` (before ``--ros-args``) it is the least an rclpy node pays for
the same traffic instead: the node's runtime (the EventsExecutor), the inputs
taken as bytes and each answer written as pre-laid-out bytes
(planar_kinematics.pipeline.wire), nothing computed: what is left is rclpy and
the middleware (node_cost.py --alternatives, subject ``floor``).
"""

import sys

from geometry_msgs.msg import TwistStamped
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.ros.runtime import spin
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState


def main():
    """Relay until SIGINT."""
    args = sys.argv
    config = config_from_file(args[args.index('--params-file') + 1])
    rclpy.init(args=args)
    node = rclpy.create_node('planar_kinematics')
    publishers = [node.create_publisher(TwistStamped, f'link_twists/{frame}', 10)
                  for _, _, frame in config.link_topics()]
    publishers.append(node.create_publisher(TwistStamped, 'body_frame/twist', 10))

    floor = '--floor' in args[:args.index('--ros-args')]
    writer = wire.TwistStamped('')   # every answer the same bytes but the stamp

    def on_joint_state(msg):
        for publisher in publishers:
            out = TwistStamped()
            out.header.stamp = msg.header.stamp
            publisher.publish(out)

    def on_joint_state_bytes(data):
        stamp = data[:12]   # the encapsulation and the header stamp, as they came
        for publisher in publishers:
            publisher.publish(writer.serialize(stamp, (0.0, 0.0, 0.0)))

    node.create_subscription(JointState, 'joint_states',
                             on_joint_state_bytes if floor else on_joint_state,
                             qos_profile_sensor_data, raw=floor)
    node.create_subscription(TwistStamped, 'body_twist', lambda msg: None,
                             qos_profile_sensor_data, raw=floor)
    try:
        if floor:
            spin(node)
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()

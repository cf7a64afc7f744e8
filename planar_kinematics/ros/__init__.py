"""
The ROS 2 front end: the node (wiring only), its output table, message builders, the runtime.

``node`` (kinematics_node), ``outputs`` (every output: topic, type, QoS, filler),
``messages`` (pure builders), ``runtime`` (spin, signals, start-up errors),
``gait_driver``.

The only layer that imports rclpy and the message packages.
"""

"""
The ROS 2 front end: the node (wiring only), message builders, the gait driver.

The only layer that imports rclpy and the message packages.
"""

"""
The per-message pipeline: parameters, input tracking, the update, health, URDF extraction.

Everything the node does except talking to ROS: imports core and locomotion, never rclpy.
"""

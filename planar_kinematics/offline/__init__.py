"""
Offline tools: bags, plots, and the bag/plot/gait command-line tools.

Runs the same pipeline as the node on recorded data; never imports rclpy.
"""

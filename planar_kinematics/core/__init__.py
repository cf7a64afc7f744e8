"""
The core: SE(2), the chain, body frames, world integration, covariances, input bounds.

Pure numpy/scipy: nothing here imports rclpy, YAML or any layer above
(locomotion, pipeline, ros, offline).
"""

"""
Locomotion: local connections of the physics models, min-perturbation frames, gaits, swimming.

Imports only :mod:`planar_kinematics.core`; no rclpy.
"""

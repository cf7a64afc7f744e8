"""
Bounds on inputs: no joint value, rate, twist component or stamp is larger than these.

Larger values are corrupt input (and products of them overflow), so the
pipeline drops a message carrying one, the parameters refuse one, and the
swim integration refuses one.
"""

MAX_MAGNITUDE = 1e100   # larger positions, rates and twist components are corrupt input
MAX_STAMP = 1e12        # seconds; ROS stamps stay below 1e10

"""
Bounds on inputs: no joint value, rate, twist component or stamp is larger than these.

Larger values are corrupt input (and products of them overflow), so the
pipeline drops a message carrying one, the parameters refuse one, and the
swim integration refuses one.
"""

import math

MAX_MAGNITUDE = 1e100   # larger positions, rates and twist components are corrupt input
MAX_STAMP = 1e12        # seconds; ROS stamps stay below 1e10


def in_bounds(values):
    """Return True when every float of a list is finite and within +-MAX_MAGNITUDE (or none)."""
    # One sum shows inf or nan anywhere (bounded values cannot overflow it), then the
    # extremes: three C calls.
    return not values or (math.isfinite(sum(values)) and -MAX_MAGNITUDE <= min(values)
                          and max(values) <= MAX_MAGNITUDE)

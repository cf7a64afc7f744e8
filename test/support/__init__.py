"""Test support: strategies, independent oracles, the ROS harness, bag and tool helpers."""

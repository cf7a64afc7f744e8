"""
The runtime: what the node does per message and per configuration change, without rclpy.

- :mod:`.update`: ``Pipeline`` (one ``Update`` per joint state), shared with the offline tools.
- :mod:`.inputs`: ``InputTracker`` and ``GapDetector``, the joint-state / twist bookkeeping.
- :mod:`.world_outputs`: odometry, poses, Jacobians and representations of one update.
- :mod:`.health`: ``Health``, the /diagnostics counters and level rules.
- :mod:`.manager`: ``ConfigManager``, parameter changes, robot_description and finished
  tables into apply or refuse decisions (``Decision``).
- :mod:`.min_perturbation_tables`: min_perturbation tables, cache only or computed aside.

Imports :mod:`planar_kinematics.pipeline.config` and
:mod:`planar_kinematics.pipeline.description`: the top of pipeline.
"""

__all__ = ['health', 'inputs', 'manager', 'min_perturbation_tables', 'update', 'world_outputs']

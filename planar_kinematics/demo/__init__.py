"""
``make demo``: the three-link swimmer on a serpenoid gait, live, recorded and plotted.

Starts ``kinematics_node`` with config/swimmer_viscous.yaml (``twist.source:
connection``: the swimmer's body velocity follows from its shape, xi = -A(r) r_dot,
and the odometry integrates it) and ``gait_driver`` with the same params file,
shows the body velocities the node publishes in a live table, records the
node's inputs and outputs into a rosbag2 and plots them with the world path of
beta and the links; it prints the net displacement per cycle from the node's
odometry beside the offline model's (planar_kinematics.locomotion.swim); it ends by itself
after ``--cycles`` gait cycles::

    python -m planar_kinematics.demo [--cycles 2] [--params config/snake_10.yaml]

DDS stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain
of its own unless the environment already sets them.

:mod:`~planar_kinematics.demo.session` plans and runs it,
:mod:`~planar_kinematics.demo.processes` supervises the node and the driver,
:mod:`~planar_kinematics.demo.recorder` records, :mod:`~planar_kinematics.demo.live_table`
shows the velocities; the analysis of the odometry is
:mod:`planar_kinematics.offline.displacement`'s.
"""

from planar_kinematics.demo.live_table import LiveTable
from planar_kinematics.demo.processes import Child, command, DemoError, ros_environment
from planar_kinematics.demo.recorder import Recorder
from planar_kinematics.demo.session import (build_parser, CONFIG_NAME, EMBEDDED_CONFIG,
                                            find_config, main, Plan, plan, run)

__all__ = ['build_parser', 'Child', 'command', 'CONFIG_NAME', 'DemoError', 'EMBEDDED_CONFIG',
           'find_config', 'LiveTable', 'main', 'Plan', 'plan', 'Recorder', 'ros_environment',
           'run']

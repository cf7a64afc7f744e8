"""
Net displacement per gait cycle: from a bag's odometry, and from the model.

:func:`read_odometry` reads the node's ``/odom`` from a bag,
:func:`displacements_per_cycle` turns it into g(t0 + k T)^-1 g(t0 + (k + 1) T)
per whole cycle, and :func:`displacement_lines` sets them beside the offline
model's (:func:`planar_kinematics.locomotion.swim.swim`) of the gait the driver
played, as the demo prints them.
"""

import math

import numpy as np
from planar_kinematics.core import se2, world
from planar_kinematics.locomotion.swim import describe_displacement, swim
from planar_kinematics.offline import bags
from planar_kinematics.pipeline.config.driver_config import gait_from_values
from planar_kinematics.pipeline.config.parameters import load_params_file
from planar_kinematics.pipeline.config.schema import GAIT_DRIVER_NAME as GAIT_NODE
from planar_kinematics.pipeline.errors import ConfigError


def read_odometry(bag_path):
    """
    Return the node's odometry in a bag, or None.

    :return: (stamps ``(K,)``, poses of beta ``(K, 3)`` with theta unwrapped, the body
        velocities ``(K, 3)`` the odometry holds from each stamp to the next)
    """
    t, poses, xis = [], [], []
    with bags.reading(bag_path) as reader:
        connections = [c for c in reader.connections if c.topic == '/odom']
        for connection, timestamp, data in (reader.messages(connections=connections)
                                            if connections else ()):
            msg = bags.deserialize(connection, timestamp, data)
            pose, twist = msg.pose.pose, msg.twist.twist
            t.append(bags.stamp_seconds(msg.header.stamp))
            poses.append((pose.position.x, pose.position.y,
                          2.0 * math.atan2(pose.orientation.z, pose.orientation.w)))
            xis.append((twist.linear.x, twist.linear.y, twist.angular.z))
    if not t:
        return None
    order = np.argsort(t, kind='stable')
    poses = np.array(poses)[order]
    poses[:, 2] = np.unwrap(poses[:, 2])
    return np.array(t)[order], poses, np.array(xis)[order]


def displacements_per_cycle(odometry, t0, period, cycles):
    """
    Return g(t0 + k T)^-1 g(t0 + (k + 1) T) for each whole cycle the odometry covers.

    Between stamps the pose follows the odometry's own rule: the velocity of a
    stamp held up to the next one, g(t) = g_k exp(xi_k (t - t_k)); a cycle may end
    up to two sample intervals after the last stamp (the gait's last tick).
    """
    t, poses, xis = odometry
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    ends = t0 + period * np.arange(int(np.floor(cycles + 1e-9)) + 1)
    ends = ends[(ends >= t[0]) & (ends <= t[-1] + 2.0 * dt + 1e-9)]
    k = np.clip(np.searchsorted(t, ends, side='right') - 1, 0, len(t) - 1)
    g = world.integrate(poses[k], xis[k], ends - t[k])
    return se2.relative(g[1:], g[:-1])


def driver_gait(config, params_path, frequency):
    """
    Return the serpenoid the gait driver plays with a params file, at ``frequency``.

    Its amplitude, phase and offset come from the file's sections for the driver
    (their defaults when it has none), its joints from the chain.
    """
    try:
        values = load_params_file(params_path, GAIT_NODE) if params_path else {}
    except ConfigError:   # no section for the driver: its defaults
        values = {}
    return gait_from_values({**values, 'joint_names': list(config.chain.joint_names),
                             'frequency': frequency})


def displacement_lines(config, odometry, t0, period, cycles, gait=None):
    """
    Return the lines of the net displacement per cycle: the odometry's, then the model's.

    :param gait: the gait played, for the model's line (only with ``twist.source:
        connection``, where the node's odometry is the model's too); None: no model line
    :return: [] when the odometry covers no whole cycle
    """
    live = displacements_per_cycle(odometry, t0, period, cycles)
    if not len(live):
        return []
    length = float(np.sum(config.chain.link_lengths))
    lines = ['net displacement per cycle (in beta at the start of the cycle):']
    lines += [f'  cycle {k + 1} (odometry):  {describe_displacement(d, length)}'
              for k, d in enumerate(live)]
    if gait is not None and config.twist.source == 'connection':
        model = swim(config, gait, cycles=1).displacements[0]
        lines.append(f'  model (planar_kinematics_gait): {describe_displacement(model, length)}')
    return lines

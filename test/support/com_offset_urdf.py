"""
A three-link URDF whose centres of mass are off the medial points, with a leaf battery.

For the momentum models' tests: each link's ``<inertial>`` sits off its link's axis
and is turned about z, joint_2 turns about -z (continuous), and a battery is fixed
to the tail off its axis.  pinocchio's parser reads the same text.
"""

import math

import numpy as np

LENGTHS = (0.4, 0.3, 0.35)


def _inertial(mass, xyz, yaw, ixx, iyy, izz, ixy=0.0):
    return (f'<inertial><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="0 0 {yaw}"/>'
            f'<mass value="{mass}"/><inertia ixx="{ixx}" ixy="{ixy}" ixz="0" iyy="{iyy}" '
            f'iyz="0" izz="{izz}"/></inertial>')


def _box(length):
    return (f'<collision><origin xyz="{length / 2} 0 0" rpy="0 0 0"/>'
            f'<geometry><box size="{length} 0.05 0.05"/></geometry></collision>')


def com_offset_snake(battery=True):
    """Return the URDF text: links tail, middle, head; joints joint_1 .. joint_2."""
    L1, L2, L3 = LENGTHS
    parts = [
        '<robot name="offset_snake">',
        f'<link name="tail">{_box(L1)}'
        f'{_inertial(1.3, (0.13, 0.03, 0.01), 0.5, 0.002, 0.012, 0.013, 0.0004)}</link>',
        f'<link name="middle">{_box(L2)}'
        f'{_inertial(0.9, (0.2, -0.04, 0.0), -0.3, 0.001, 0.006, 0.0065)}</link>',
        f'<link name="head">{_box(L3)}'
        f'{_inertial(0.7, (0.1, 0.02, 0.0), 1.1, 0.0009, 0.004, 0.0045, -0.0002)}</link>',
        f'<joint name="joint_1" type="revolute"><parent link="tail"/><child link="middle"/>'
        f'<origin xyz="{L1} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>',
        f'<joint name="joint_2" type="continuous"><parent link="middle"/><child link="head"/>'
        f'<origin xyz="{L2} 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/></joint>']
    if battery:
        parts += [
            '<link name="battery">'
            f'{_inertial(0.5, (0.0, 0.0, -0.01), 0.0, 0.0003, 0.0005, 0.0006)}</link>',
            '<joint name="battery_mount" type="fixed"><parent link="tail"/>'
            '<child link="battery"/><origin xyz="0.3 -0.05 0.02" rpy="0 0 0.8"/></joint>']
    parts.append('</robot>')
    return '\n'.join(parts)


# The floating chain of this URDF as the node's parameters give it, base link the tail.
URDF = {'chain.description': 'urdf', 'robot_description': com_offset_snake(),
        'chain.base_link': 'tail', 'twist.source': 'connection', 'physics.model': 'floating'}


def _pinocchio_q(model, q_by_name):
    import pinocchio as pin
    q = pin.neutral(model)
    for k in range(2, model.njoints):
        iq, value = model.idx_qs[k], q_by_name[model.names[k]]
        if model.nqs[k] == 2:   # continuous: cos, sin
            q[iq:iq + 2] = math.cos(value), math.sin(value)
        else:
            q[iq] = value
    return q


def pinocchio_locked_inertia(text, config, r):
    """
    Return pinocchio's joint-space inertia of the URDF at shape r, in [xi_b; r_dot].

    pinocchio's planar root is the tail's URDF frame f_1 with its LOCAL twist; the
    base frame is the tail's medial frame g_1 = f_1 (L_1 / 2, 0, 0), so the root's
    twist is (v_x, v_y - omega L_1 / 2, omega) of xi_b, and each URDF joint's velocity
    is its sign times r_dot (alpha = sign q).
    """
    import pinocchio as pin   # only the tests that skip without it call this
    model = pin.buildModelFromXML(text, pin.JointModelPlanar())
    signs = np.array(config.description.joint_signs or (1.0,) * config.chain.n)
    q = _pinocchio_q(model, dict(zip(config.chain.joint_names, signs * r)))
    M = pin.crba(model, model.createData(), q)
    M = np.triu(M) + np.triu(M, 1).T                  # pinocchio fills the upper triangle
    n = config.chain.n
    T = np.zeros((model.nv, 3 + n))
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 1.0, -LENGTHS[0] / 2], [0.0, 0.0, 1.0]]
    for j, name in enumerate(config.chain.joint_names):
        T[model.idx_vs[model.getJointId(name)], 3 + j] = signs[j]
    return T.T @ M @ T

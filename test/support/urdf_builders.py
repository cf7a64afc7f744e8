"""
URDF text written by hand for the URDF tests: links, joints and a xacro-like snake.

The snake has a camera, an optical frame and an IMU on fixed joints, as xacro
sensor macros add them, and a gazebo tag, so that extraction must skip them.
"""

import math

LENGTHS = [0.30, 0.25, 0.25, 0.20, 0.35]
MASSES = [1.2, 0.9, 0.8, 0.7, 1.5]


def inertial(mass):
    """Return a URDF inertial of this mass, its centre 0.1 m along x."""
    return (f'<inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>')


def link(name, length, mass=None, geometry='box', collision=True):
    """Return a URDF link of this length along x: box, cylinder or mesh geometry."""
    if geometry == 'box':
        shape = (f'<origin xyz="{length / 2} 0 0" rpy="0 0 0"/>'
                 f'<geometry><box size="{length} 0.08 0.06"/></geometry>')
    elif geometry == 'cylinder':
        # A cylinder lies along its local z: turned onto x by pitch pi/2.
        shape = (f'<origin xyz="{length / 2} 0 0" rpy="0 {math.pi / 2} 0"/>'
                 f'<geometry><cylinder radius="0.04" length="{length}"/></geometry>')
    else:
        shape = ('<origin xyz="0 0 0" rpy="0 0 0"/>'
                 '<geometry><mesh filename="package://snake/meshes/head.stl"/></geometry>')
    parts = [f'<link name="{name}">',
             f'<visual>{shape}<material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>'
             '</visual>']
    if collision:
        parts.append(f'<collision>{shape}</collision>')
    if mass is not None:
        parts.append(inertial(mass))
    parts.append('</link>')
    return ''.join(parts)


def joint(name, parent, child, x, kind='revolute', axis='0 0 1', y=0.0, z=0.0, rpy='0 0 0',
          limits=(-1.57, 1.57)):
    """Return a URDF joint at (x, y, z), rpy from parent to child; axis None for none."""
    axis_element = '' if axis is None else f'<axis xyz="{axis}"/>'
    limit = (f'<limit lower="{limits[0]}" upper="{limits[1]}" effort="10" velocity="3"/>'
             if kind in ('revolute', 'prismatic') else '')
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{x} {y} {z}" rpy="{rpy}"/>'
            f'{axis_element}{limit}<dynamics damping="0.1"/></joint>')


def snake(prefix='snake/', lengths=LENGTHS, masses=MASSES, axes=None, types=None,
          geometry='box', sensors=True, extra=''):
    """Return a xacro-expanded snake URDF: links prefix link_1..N, joints prefix joint_1.."""
    N = len(lengths)
    axes = axes or ['0 0 1'] * (N - 1)
    types = types or ['revolute'] * (N - 1)
    parts = ['<?xml version="1.0"?>', '<robot name="snake">']
    for i in range(N):
        parts.append(link(f'{prefix}link_{i + 1}', lengths[i],
                          None if masses is None else masses[i],
                          geometry if i == N - 1 else 'box'))
    for k in range(N - 1):
        parts.append(joint(f'{prefix}joint_{k + 1}', f'{prefix}link_{k + 1}',
                           f'{prefix}link_{k + 2}', lengths[k], types[k], axes[k]))
    if sensors:
        # A camera at the head and an IMU on link 3, as xacro sensor macros add them.
        parts.append(f'<link name="{prefix}camera_link"><visual><geometry><box '
                     'size="0.02 0.05 0.02"/></geometry></visual>'
                     f'{inertial(0.05)}</link>')
        parts.append(joint(f'{prefix}camera_joint', f'{prefix}link_{N}',
                           f'{prefix}camera_link', lengths[-1], 'fixed', None, z=0.03))
        parts.append(f'<link name="{prefix}camera_optical_frame"/>')
        parts.append(joint(f'{prefix}camera_optical_joint', f'{prefix}camera_link',
                           f'{prefix}camera_optical_frame', 0.0, 'fixed', None,
                           rpy=f'{-math.pi / 2} 0 {-math.pi / 2}'))
        parts.append(f'<link name="{prefix}imu_link"/>')
        parts.append(joint(f'{prefix}imu_joint', f'{prefix}link_3', f'{prefix}imu_link',
                           0.1, 'fixed', None, y=0.02, z=0.04))
    parts.append(extra)
    parts.append('<gazebo reference="snake/link_1"><material>Gazebo/Grey</material></gazebo>')
    parts.append('</robot>')
    return '\n'.join(parts)

"""
URDF -> chain description: snake-robot URDFs, pinocchio cross-checks, every refusal.

The URDFs are written as xacro would expand them for real snake robots:
links with visual, collision and inertial elements, a fixed camera link at
the head and an IMU on a middle link, prefixed names (``snake/link_1``), a
joint about -z.  Expected lengths and masses are the numbers written into the
URDF; the kinematics of an extracted chain is checked against pinocchio's
reading of the same URDF (its own parser and joint models).
"""

import math

from builtin_interfaces.msg import Time
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.pipeline.parameters import build_config
from planar_kinematics.pipeline.update import Pipeline, PUBLISHED
from planar_kinematics.pipeline.urdf import chain_description
from planar_kinematics.ros import messages
import pytest

LENGTHS = [0.30, 0.25, 0.25, 0.20, 0.35]
MASSES = [1.2, 0.9, 0.8, 0.7, 1.5]


def _inertial(mass):
    return (f'<inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>')


def _link(name, length, mass=None, geometry='box', collision=True):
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
        parts.append(_inertial(mass))
    parts.append('</link>')
    return ''.join(parts)


def _joint(name, parent, child, x, kind='revolute', axis='0 0 1', y=0.0, z=0.0, rpy='0 0 0'):
    axis_element = '' if axis is None else f'<axis xyz="{axis}"/>'
    limit = ('<limit lower="-1.57" upper="1.57" effort="10" velocity="3"/>'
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
        parts.append(_link(f'{prefix}link_{i + 1}', lengths[i],
                           None if masses is None else masses[i],
                           geometry if i == N - 1 else 'box'))
    for k in range(N - 1):
        parts.append(_joint(f'{prefix}joint_{k + 1}', f'{prefix}link_{k + 1}',
                            f'{prefix}link_{k + 2}', lengths[k], types[k], axes[k]))
    if sensors:
        # A camera at the head and an IMU on link 3, as xacro sensor macros add them.
        parts.append(f'<link name="{prefix}camera_link"><visual><geometry><box '
                     'size="0.02 0.05 0.02"/></geometry></visual>'
                     f'{_inertial(0.05)}</link>')
        parts.append(_joint(f'{prefix}camera_joint', f'{prefix}link_{N}',
                            f'{prefix}camera_link', lengths[-1], 'fixed', None, z=0.03))
        parts.append(f'<link name="{prefix}camera_optical_frame"/>')
        parts.append(_joint(f'{prefix}camera_optical_joint', f'{prefix}camera_link',
                            f'{prefix}camera_optical_frame', 0.0, 'fixed', None,
                            rpy=f'{-math.pi / 2} 0 {-math.pi / 2}'))
        parts.append(f'<link name="{prefix}imu_link"/>')
        parts.append(_joint(f'{prefix}imu_joint', f'{prefix}link_3', f'{prefix}imu_link',
                            0.1, 'fixed', None, y=0.02, z=0.04))
    parts.append(extra)
    parts.append('<gazebo reference="snake/link_1"><material>Gazebo/Grey</material></gazebo>')
    parts.append('</robot>')
    return '\n'.join(parts)


# -- extraction ---------------------------------------------------------------


ROS2_CONTROL = """
<ros2_control name="snake" type="system">
  <hardware><plugin>mock_components/GenericSystem</plugin></hardware>
  <joint name="snake/joint_1"><command_interface name="position"/>
    <state_interface name="position"/><state_interface name="velocity"/></joint>
</ros2_control>
<transmission name="snake/transmission_1">
  <type>transmission_interface/SimpleTransmission</type>
  <joint name="snake/joint_1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
  <actuator name="snake/motor_1"><mechanicalReduction>1</mechanicalReduction></actuator>
</transmission>
<gazebo><plugin name="gazebo_ros2_control" filename="libgazebo_ros2_control.so"/></gazebo>
<material name="blue"><color rgba="0 0 1 1"/></material>
"""


def test_snake_with_sensors_prefixes_and_a_minus_z_joint(capsys):
    text = snake(axes=['0 0 1', '0 0 -1', '0 0 1', '0 0 1'],
                 types=['revolute', 'continuous', 'revolute', 'revolute'], extra=ROS2_CONTROL)
    d = chain_description(text)
    assert capsys.readouterr().err == ''   # ros2_control, transmission: no parser noise
    assert d.link_names == tuple(f'snake/link_{i}' for i in range(1, 6))
    assert d.joint_names == tuple(f'snake/joint_{k}' for k in range(1, 5))
    assert d.joint_types == ('revolute',) * 4
    assert d.joint_signs == (1.0, -1.0, 1.0, 1.0)
    assert d.link_lengths == pytest.approx(LENGTHS, abs=1e-12)
    assert d.link_masses == pytest.approx(MASSES)   # sensor masses not added
    chain = Chain.from_description(**d.chain_keywords())
    assert chain.N == 5 and chain.n == 4


def test_last_link_length_from_cylinder_box_or_parameter_and_mesh_needs_parameter():
    assert chain_description(snake(geometry='cylinder')).link_lengths[-1] == \
        pytest.approx(LENGTHS[-1], abs=1e-9)
    # Visual only (no collision): the visual gives the extent.
    text = snake(sensors=False).replace(
        '<collision><origin xyz="0.175 0 0" rpy="0 0 0"/><geometry><box size="0.35 0.08 0.06"/>'
        '</geometry></collision>', '')
    assert 'link_5"><visual>' in text and text.count('<collision>') == 4
    assert chain_description(text).link_lengths[-1] == pytest.approx(0.35)
    assert chain_description(snake(), end_link_length=0.5).link_lengths[-1] == 0.5
    with pytest.raises(ValueError, match=r"^link 'snake/link_5'.*mesh.*chain.end_link_length$"):
        chain_description(snake(geometry='mesh'))
    assert chain_description(snake(geometry='mesh'), end_link_length=0.3).link_lengths[-1] == 0.3


def test_prismatic_along_minus_x_and_no_masses():
    d = chain_description(snake(prefix='', masses=None, sensors=False,
                                types=['revolute', 'prismatic', 'revolute', 'prismatic'],
                                axes=['0 0 1', '-1 0 0', '0 0 -1', '1 0 0']))
    assert d.link_names[0] == 'link_1'
    assert d.joint_types == ('revolute', 'prismatic', 'revolute', 'prismatic')
    assert d.joint_signs == (1.0, -1.0, -1.0, 1.0)
    assert d.link_masses is None


def test_fixed_base_arm_root_and_fixed_mount_are_ground():
    text = ('<robot name="arm"><link name="world"/><link name="base_link">'
            '<visual><geometry><cylinder radius="0.1" length="0.05"/></geometry></visual></link>'
            + _joint('world_to_base', 'world', 'base_link', 0.5, 'fixed', None, y=0.2, z=0.7,
                     rpy='0 0 0.3')
            + _link('upper', 0.4, 2.0) + _link('fore', 0.3, 1.0)
            + _joint('shoulder', 'base_link', 'upper', 0.0, 'revolute', '0 0 1', z=0.05)
            + _joint('elbow', 'upper', 'fore', 0.4, 'revolute', '0 0 -1')
            + '</robot>')
    d = chain_description(text, base='fixed')
    assert d.link_names == ('upper', 'fore')
    assert d.joint_names == ('shoulder', 'elbow')
    assert d.joint_signs == (1.0, -1.0)
    assert d.link_lengths == pytest.approx([0.4, 0.3])
    assert d.link_masses == pytest.approx([2.0, 1.0])
    # As a mobile chain the root 'world' would be link 1, and the fixed mount refused.
    with pytest.raises(ValueError, match=r"^joint 'world_to_base' is fixed but movable"):
        chain_description(text)


# -- against pinocchio ----------------------------------------------------------


def _pinocchio_frames(text, q_urdf, v_urdf, names):
    """Return pinocchio's (x, y, yaw) and LOCAL (v_x, v_y, omega) of each named frame."""
    pin = pytest.importorskip('pinocchio')
    model = pin.buildModelFromXML(text)
    data = model.createData()
    q, v = pin.neutral(model), np.zeros(model.nv)
    for k in range(1, model.njoints):
        name = model.names[k]
        value, rate = q_urdf[name], v_urdf[name]
        iq, iv = model.idx_qs[k], model.idx_vs[k]
        if model.nqs[k] == 2:   # continuous: (cos, sin)
            q[iq:iq + 2] = math.cos(value), math.sin(value)
        else:
            q[iq] = value
        v[iv] = rate
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    poses, twists = [], []
    for name in names:
        fid = model.getFrameId(name)
        M = data.oMf[fid]
        poses.append([M.translation[0], M.translation[1],
                      math.atan2(M.rotation[1, 0], M.rotation[0, 0])])
        motion = pin.getFrameVelocity(model, data, fid, pin.LOCAL)
        twists.append([motion.linear[0], motion.linear[1], motion.angular[2]])
    return np.array(poses), np.array(twists)


@pytest.mark.parametrize('seed', range(3))
def test_extracted_chain_moves_like_pinocchio_reads_the_urdf(seed):
    """Fixed base: every URDF link frame is f_i; signs applied through the pipeline."""
    rng = np.random.default_rng(seed)
    lengths = [0.3, 0.2, 0.25, 0.15]
    links = ''.join(_link(f'arm/link_{i + 1}', lengths[i], 0.5 + i) for i in range(4))
    types = ['revolute', 'continuous', 'prismatic', 'revolute']
    axes = ['0 0 1', '0 0 -1', '-1 0 0', '0 0 -1']
    joints = _joint('arm/joint_1', 'arm/base', 'arm/link_1', 0.0, types[0], axes[0])
    for k in range(1, 4):
        joints += _joint(f'arm/joint_{k + 1}', f'arm/link_{k}', f'arm/link_{k + 1}',
                         lengths[k - 1], types[k], axes[k])
    text = (f'<robot name="arm"><link name="arm/base"/>{links}{joints}'
            '<link name="arm/tool"/>'
            + _joint('arm/tool_joint', 'arm/link_4', 'arm/tool', 0.15, 'fixed', None)
            + '</robot>')
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'chain.base': 'fixed', 'publish.frames': ['proximal'],
                           'body_frame.type': 'link', 'body_frame.link': 'arm/link_1'})
    chain = config.chain
    q = rng.uniform(-1.0, 1.0, 4)
    q_dot = rng.normal(size=4)
    names = list(chain.joint_names)
    expected_poses, expected_twists = _pinocchio_frames(
        text, dict(zip(names, q)), dict(zip(names, q_dot)), chain.link_names)
    # The chain's joint values are alpha = sign q.
    r = np.array(config.joint_signs) * q
    f = chain.forward_kinematics(r).f
    assert np.allclose(f[:, :2], expected_poses[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (f[:, 2] - expected_poses[:, 2]))), 0.0,
                       atol=1e-12)
    # The node's path: URDF positions and velocities in, the signs applied inside.
    update = Pipeline(config).joint_state(1.0, names, q.tolist(), q_dot.tolist())
    assert update.outcome == PUBLISHED
    assert np.allclose(update.links.f, expected_twists, atol=1e-12)


def test_mobile_snake_relative_poses_match_pinocchio():
    text = snake(axes=['0 0 1', '0 0 -1', '0 0 -1', '0 0 1'])
    config = build_config({'chain.description': 'urdf', 'robot_description': text})
    q = np.array([0.3, -0.7, 0.4, 1.1])
    names = list(config.chain.joint_names)
    poses, _ = _pinocchio_frames(text, dict(zip(names, q)), dict.fromkeys(names, 0.0),
                                 config.chain.link_names)
    f = config.chain.forward_kinematics(np.array(config.joint_signs) * q).f
    # Chain poses are relative to g_b; pinocchio's to the root link's frame, f_1.
    relative = se2.compose(se2.inverse(f[0]), f)
    assert np.allclose(relative[:, :2], poses[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (relative[:, 2] - poses[:, 2]))), 0.0, atol=1e-12)


# -- parameters ---------------------------------------------------------------


def test_build_config_reads_parameter_then_topic_and_keeps_other_parameters():
    text = snake()
    values = {'chain.description': 'urdf', 'chain.base_link': 'snake/link_2',
              'body_frame.type': 'link', 'body_frame.link': 'snake/link_4',
              'chain.link_names': ['ignored']}
    with pytest.raises(ValueError, match=r'^robot_description: chain.description = urdf, '
                                         r'but the parameter is empty and nothing came'):
        build_config(values)
    from_topic = build_config(values, robot_description=text)
    from_parameter = build_config({**values, 'robot_description': text},
                                  robot_description='<robot name="other"/>')
    for config in (from_topic, from_parameter):
        assert config.chain.link_names[1] == 'snake/link_2'
        assert config.chain.base_link == 1
        assert config.body_frame.link == 3
        assert config.joint_signs == ()   # no -z joint: nothing to negate
    with pytest.raises(ValueError, match=r"^robot_description \(topic\): link 'snake/link_3' "
                                         'branches'):
        build_config(values, robot_description=snake(extra=_link('snake/fin', 0.1) + _joint(
            'snake/fin_joint', 'snake/link_3', 'snake/fin', 0.1)))
    with pytest.raises(ValueError, match=r'^chain.end_link_length = -1.0'):
        build_config({**values, 'chain.end_link_length': -1.0}, robot_description=text)
    with pytest.raises(ValueError, match=r'^chain.description = .xml.: must be one of'):
        build_config({'chain.description': 'xml'})


def test_names_that_are_not_topic_tokens_are_refused():
    text = snake(prefix='snake-')
    with pytest.raises(ValueError, match=r"^robot_description link names\[0\] = 'snake-link_1'"
                                         ': must be letters'):
        build_config({'chain.description': 'urdf', 'robot_description': text})
    # '/'-joined tokens are fine with parameters as well.
    config = build_config({'chain.link_names': ['a/b', 'c'], 'chain.link_lengths': [1, 1],
                           'chain.joint_names': ['j']})
    assert config.link_topics()[0][2] == 'a/b'
    for bad in ('/a', 'a//b', 'a/', 'a/1b'):
        with pytest.raises(ValueError, match=r'^chain.link_names\[0\]'):
            build_config({'chain.link_names': [bad, 'c'], 'chain.link_lengths': [1, 1],
                          'chain.joint_names': ['j']})


# -- refusals: one line naming the joint or link ----------------------------------

REFUSALS = {
    'branch': (snake(sensors=False, extra=_link('snake/leg', 0.1) + _joint(
        'snake/leg_joint', 'snake/link_2', 'snake/leg', 0.1, 'revolute', '0 0 1')),
        r"^link 'snake/link_2' branches: joints 'snake/joint_2', 'snake/leg_joint'"),
    'y offset': (snake(sensors=False).replace('origin xyz="0.25 0.0 0.0"',
                                              'origin xyz="0.25 0.01 0"', 1),
                 r"^joint 'snake/joint_2': origin y = 0.01 m: not on the x axis of link "
                 "'snake/link_2'"),
    'z offset': (snake(sensors=False).replace('origin xyz="0.3 0.0 0.0"',
                                              'origin xyz="0.3 0 0.02"'),
                 r"^joint 'snake/joint_1': origin z = 0.02 m"),
    'x axis': (snake(axes=['0 0 1', '1 0 0', '0 0 1', '0 0 1']),
               r"^joint 'snake/joint_2': revolute axis \(1.0, 0.0, 0.0\) is not planar"),
    'tilted axis': (snake(axes=['0 0 1', '0 0 1', '0 0.1 1', '0 0 1']),
                    r"^joint 'snake/joint_3': revolute axis .* is not planar: must be about"),
    'missing axis': (snake(axes=['0 0 1', '0 0 1', '0 0 1', None]),
                     r"^joint 'snake/joint_4': revolute axis absent, so \(1, 0, 0\)"),
    'prismatic along z': (snake(types=['revolute', 'prismatic', 'revolute', 'revolute']),
                          r"^joint 'snake/joint_2': prismatic axis .* must be along \+-x"),
    'floating': (snake(types=['revolute', 'floating', 'revolute', 'revolute']),
                 r"^joint 'snake/joint_2': type 'floating' is not planar serial"),
    'planar': (snake(types=['planar', 'revolute', 'revolute', 'revolute']),
               r"^joint 'snake/joint_1': type 'planar' is not planar serial"),
    'yaw at zero': (snake(sensors=False).replace('origin xyz="0.25 0.0 0.0" rpy="0 0 0"',
                                                 'origin xyz="0.25 0.0 0.0" rpy="0 0 0.2"', 1),
                    r"^joint 'snake/joint_2': origin rpy = \[0.0, 0.0, 0.2\] turns link "
                    "'snake/link_3' at zero position"),
    'roll': (snake(sensors=False).replace('origin xyz="0.3 0.0 0.0" rpy="0 0 0"',
                                          'origin xyz="0.3 0.0 0.0" rpy="0.5 0 0"', 1),
             r"^joint 'snake/joint_1': origin rpy = .* tilts the z axis out of the plane"),
    'flipped': (snake(sensors=False).replace('origin xyz="0.3 0.0 0.0" rpy="0 0 0"',
                                             f'origin xyz="0.3 0.0 0.0" rpy="0 0 {math.pi}"', 1),
                r"^joint 'snake/joint_1': origin rpy = .* turns link"),
    'backwards': (snake(sensors=False).replace('origin xyz="0.3 0.0 0.0"',
                                               'origin xyz="-0.3 0 0"'),
                  r"^joint 'snake/joint_1': origin x = -0.3 m: must be positive"),
    'fixed in the middle': (snake(types=['revolute', 'fixed', 'revolute', 'revolute']),
                            r"^joint 'snake/joint_2' is fixed but movable joints follow it"),
    'partial masses': (snake(masses=[1.0, 1.0, None, 1.0, 1.0]),
                       r"^link 'snake/link_3' has no <inertial> mass"),
    'zero mass': (snake(masses=[1.0, 1.0, 0.0, 1.0, 1.0]),
                  r"^link 'snake/link_3': inertial mass = 0.0 kg: must be positive"),
    'no geometry': (snake(sensors=False).replace(
        _link('snake/link_5', 0.35, 1.5), '<link name="snake/link_5"/>'),
        r"^link 'snake/link_5' is the last link and has no geometry"),
    'undefined link': (snake(sensors=False, extra=_joint('snake/ghost_joint', 'snake/link_5',
                                                         'snake/ghost', 0.1, 'fixed', None)),
                       r"^joint 'snake/ghost_joint': child link 'snake/ghost' is not defined"),
    'two roots': (snake(sensors=False, extra='<link name="stray"/>'),
                  r"^robot_description has several root links \['snake/link_1', 'stray'\]"),
    'two parents': (snake(sensors=False, extra=_joint('snake/again', 'snake/link_1',
                                                      'snake/link_3', 0.1, 'revolute')),
                    r"^link 'snake/link_3' has two parent joints"),
    'duplicate link': (snake(sensors=False, extra=_link('snake/link_2', 0.1)),
                       r"^link 'snake/link_2' is defined twice"),
    'not xml': ('<robot name="x"><link name="a">', r'^robot_description is not a valid URDF'),
    'bad joint type': (snake(types=['hinge', 'revolute', 'revolute', 'revolute']),
                       r'^robot_description is not a valid URDF: .*Invalid joint type'),
    'empty': ('  ', r'^robot_description is empty$'),
}


@pytest.mark.parametrize('case', sorted(REFUSALS))
def test_refusals_name_the_joint_or_link_in_one_line(case, capsys):
    text, pattern = REFUSALS[case]
    with pytest.raises(ValueError, match=pattern) as error:
        chain_description(text)
    assert '\n' not in str(error.value)
    # And through the parameters, prefixed with the source.
    with pytest.raises(ValueError, match=r'^robot_description'):
        build_config({'chain.description': 'urdf', 'robot_description': text})
    assert capsys.readouterr().err == ''   # the parser's warnings are not printed


def test_fixed_chain_without_movable_joint_is_refused():
    text = '<robot name="r"><link name="a"/><link name="b"/>' + _joint(
        'j', 'a', 'b', 0.1, 'fixed', None) + '</robot>'
    with pytest.raises(ValueError, match=r"^robot_description \('r'\) has no movable joint"):
        chain_description(text, base='fixed')


def test_body_frame_of_urdf_chain_is_usable():
    config = build_config({'chain.description': 'urdf', 'robot_description': snake(),
                           'body_frame.type': 'com_mean'})
    assert isinstance(config.body_frame, BodyFrame)
    assert np.allclose(config.body_frame.weights, np.array(MASSES) / sum(MASSES))


def test_tf_to_the_urdf_root_hangs_robot_state_publishers_tree_on_the_node_frames():
    """
    Check that the URDF tree hung under beta at its root lands on the node's frames.

    tf.links = the URDF root: beta -> root on /tf, then the URDF's own root -> link_k
    (pinocchio, as robot_state_publisher would compute them) give the node's f_k.
    """
    text = snake(axes=['0 0 1', '0 0 -1', '0 0 1', '0 0 -1'])
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'tf.enabled': True, 'tf.links': 'snake/link_1',
                           'publish.frames': ['proximal']})
    assert config.tf_links_frames() == [('proximal', 0, 'snake/link_1')]
    names = list(config.chain.joint_names)
    q = np.array([0.4, -0.3, 0.9, 0.2])
    pipeline = Pipeline(config)
    pipeline.body_twist(1.0, [0.0, 0.0, 0.0])
    update = pipeline.joint_state(1.0, names, q.tolist(), [0.0] * 4)
    assert update.outcome == PUBLISHED
    message = messages.fill_tf(messages.tf_output(config), Time(sec=1), None, update.poses)
    (transform,) = message.transforms
    assert (transform.header.frame_id, transform.child_frame_id) == ('body', 'snake/link_1')
    t = transform.transform
    beta_root = [t.translation.x, t.translation.y,
                 2.0 * math.atan2(t.rotation.z, t.rotation.w)]
    root_links, _ = _pinocchio_frames(text, dict(zip(names, q)), dict.fromkeys(names, 0.0),
                                      config.chain.link_names)
    hung = se2.compose(np.array(beta_root), root_links)
    f_beta = np.asarray(update.poses.f)
    assert np.allclose(hung[:, :2], f_beta[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (hung[:, 2] - f_beta[:, 2]))), 0.0, atol=1e-12)


def _stacked_snake(joints=16):
    """
    Return a URDF shaped like urdf2casadi's examples/urdf/snake_robot.urdf.

    A base link and ``joints`` links of cylinders, joint1..N revolute with
    axes alternating z and y, every origin at 0 (the links are stacked, not
    laid along x): not planar, and its lengths are zero too.
    """
    parts = ['<?xml version="1.0"?>', '<robot name="snake_robot">',
             '<link name="base_link"><collision><geometry><cylinder length="0.62" '
             'radius="0.143"/></geometry></collision></link>']
    for k in range(1, joints + 1):
        parent = 'base_link' if k == 1 else f'link{k - 1}'
        axis = '0 0 1' if k % 2 else '0 1 0'
        parts.append(f'<joint name="joint{k}" type="revolute"><parent link="{parent}"/>'
                     f'<child link="link{k}"/><origin rpy="0 0 0" xyz="0 0 0"/>'
                     f'<axis xyz="{axis}"/><limit effort="300" velocity="1.0" lower="-3.14" '
                     'upper="3.14"/></joint>')
        parts.append(f'<link name="link{k}"><collision><origin rpy="0 0 0" xyz="0 0 1"/>'
                     '<geometry><cylinder length="0.104" radius="0.4285"/></geometry>'
                     '</collision><inertial><mass value="1"/><inertia ixx="1" ixy="0" '
                     'ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>')
    parts.append('</robot>')
    return '\n'.join(parts)


@pytest.mark.parametrize('base', ['mobile', 'fixed'])
def test_non_planar_axis_is_named_before_any_origin_or_length(base):
    # joint1 (about z, origin 0) would be refused for its zero length; joint2's y axis
    # is the decisive reason and must come first.
    with pytest.raises(ValueError, match=r"^joint 'joint2': revolute axis \(0.0, 1.0, 0.0\) "
                                         r'is not planar: must be about \+-z'):
        chain_description(_stacked_snake(), base=base)
    # A later non-planar type is also named before an earlier origin.
    text = snake(sensors=False, types=['revolute', 'revolute', 'revolute', 'floating']).replace(
        'origin xyz="0.3 0.0 0.0"', 'origin xyz="0 0 0"')
    with pytest.raises(ValueError, match=r"^joint 'snake/joint_4': type 'floating'"):
        chain_description(text)
    # With every axis about z, the origins are judged: joint1's zero length.
    planar = _stacked_snake().replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 1"/>')
    with pytest.raises(ValueError, match=r"^joint 'joint(1|2)': origin x = 0.0 m: must be "
                                         'positive'):
        chain_description(planar, base=base)

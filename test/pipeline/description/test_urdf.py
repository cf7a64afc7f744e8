"""
URDF -> chain description: snake-robot URDFs, pinocchio cross-checks, every refusal.

The URDFs are written as xacro would expand them for real snake robots:
links with visual, collision and inertial elements, a fixed camera link at
the head and an IMU on a middle link, prefixed names (``snake/link_1``), a
joint about -z.  Expected lengths and masses are the numbers written into the
URDF; the kinematics of an extracted chain is checked against pinocchio's
reading of the same URDF (its own parser and joint models).
"""

import itertools
import math

from builtin_interfaces.msg import Time
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.description.urdf import chain_description, momentum_inertials
from planar_kinematics.pipeline.runtime.update import frame_ids, Pipeline, PUBLISHED
from planar_kinematics.ros import messages
import pytest
from support.urdf_builders import joint as _joint, LENGTHS, link as _link, MASSES, snake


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


def test_last_link_length_from_cylinder_box_or_parameter_and_a_mesh_waits_for_it():
    assert chain_description(snake(geometry='cylinder')).link_lengths[-1] == \
        pytest.approx(LENGTHS[-1], abs=1e-9)
    # Visual only (no collision): the visual gives the extent.
    text = snake(sensors=False).replace(
        '<collision><origin xyz="0.175 0 0" rpy="0 0 0"/><geometry><box size="0.35 0.08 0.06"/>'
        '</geometry></collision>', '')
    assert 'link_5"><visual>' in text and text.count('<collision>') == 4
    assert chain_description(text).link_lengths[-1] == pytest.approx(0.35)
    assert chain_description(snake(), end_link_length=0.5).link_lengths[-1] == 0.5
    # A mesh: accepted, its length unknown until the parameter gives it.
    assert not chain_description(snake(geometry='mesh')).end_length_known
    given = chain_description(snake(geometry='mesh'), end_link_length=0.3)
    assert given.end_length_known and given.link_lengths[-1] == 0.3


def _hand_rotation(roll, pitch, yaw):
    """Return URDF's R = Rz(yaw) Ry(pitch) Rx(roll), composed from the three axis rotations."""
    def about(axis, angle):
        c, s = math.cos(angle), math.sin(angle)
        i, j = [k for k in range(3) if k != axis]
        R = np.eye(3)
        R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
        return R if axis != 1 else R.T   # about y: z -> x is the positive sense
    return about(2, yaw) @ about(1, pitch) @ about(0, roll)


@pytest.mark.parametrize('shape', ['box', 'cylinder'])
def test_last_link_length_from_geometry_under_a_combined_rpy_rotation(shape):
    # Under a rotation about one axis R and R^T have entries of equal magnitude; about
    # three axes they do not, so a transposed rotation gives a wrong length.
    xyz, rpy = np.array([0.05, 0.01, -0.02]), (0.4, -0.7, 1.1)
    R = _hand_rotation(*rpy)
    if shape == 'box':
        size = np.array([0.3, 0.08, 0.06])
        geometry = '<box size="0.3 0.08 0.06"/>'
        corners = np.array(list(itertools.product((-0.5, 0.5), repeat=3))) * size
        expected = np.max(xyz[0] + corners @ R[0])
    else:
        geometry = '<cylinder radius="0.04" length="0.3"/>'
        # The farthest x of the rims at z = +-l/2, sampled finely around the axis.
        phi = np.linspace(0.0, 2.0 * math.pi, 200_001)
        rim = np.stack([0.04 * np.cos(phi), 0.04 * np.sin(phi), np.full_like(phi, 0.15)], -1)
        expected = xyz[0] + max(np.max(rim @ R[0]), np.max(rim * [1, 1, -1] @ R[0]))
    origin = (f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>')
    text = ('<robot name="two">' + _link('link_1', 0.4)
            + f'<link name="link_2"><collision>{origin}<geometry>{geometry}</geometry>'
            '</collision></link>' + _joint('joint_1', 'link_1', 'link_2', 0.4) + '</robot>')
    assert chain_description(text).link_lengths == pytest.approx([0.4, expected], abs=1e-9)
    assert R[0, 1] != pytest.approx(R[1, 0], abs=0.05)   # R is not symmetric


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
    # Joint 1 sits where the mount puts it in the ground's plane frame (its height is
    # the lift's); as a mobile chain the root 'world', merged with base_link, is link 1
    # and the mount is its joint origin.
    assert d.base_pose == pytest.approx((0.5, 0.2, 0.3))
    mobile = chain_description(text)
    assert mobile.link_names == ('world', 'upper', 'fore')
    assert mobile.joint_origins[0] == pytest.approx((0.5, 0.2, 0.3))
    assert mobile.frames[1].position == pytest.approx((0.0, 0.0, 0.75))


# -- against pinocchio ----------------------------------------------------------


def _pinocchio_frames(text, q_urdf, v_urdf, names):
    """Return pinocchio's (x, y, yaw) and LOCAL 6-D twist (linear, angular) of each named frame."""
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
        twists.append(list(motion.linear) + list(motion.angular))
    return np.array(poses), np.array(twists)


def _fixed_arm_moves_like_pinocchio(seed, types, axes):
    """Check a fixed-base arm URDF: every link frame f_i, signs applied through the pipeline."""
    rng = np.random.default_rng(seed)
    lengths = [0.3, 0.2, 0.25, 0.15]
    links = ''.join(_link(f'arm/link_{i + 1}', lengths[i], 0.5 + i) for i in range(4))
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
    # The chain's joint values are alpha = sign q (no signs given: all +1).
    r = np.array(config.description.joint_signs or [1.0] * 4) * q
    f = chain.forward_kinematics(r).f
    assert np.allclose(f[:, :2], expected_poses[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (f[:, 2] - expected_poses[:, 2]))), 0.0,
                       atol=1e-12)
    # The node's path: URDF positions and velocities in, the signs applied inside.
    update = Pipeline(config).joint_state(1.0, names, q.tolist(), q_dot.tolist())
    assert update.outcome == PUBLISHED
    assert np.allclose(update.links.f, expected_twists, atol=1e-12)


@pytest.mark.parametrize('seed', range(3))
def test_extracted_chain_moves_like_pinocchio_reads_the_urdf(seed):
    """Fixed base: every URDF link frame is f_i; signs applied through the pipeline."""
    _fixed_arm_moves_like_pinocchio(seed, ['revolute', 'continuous', 'prismatic', 'revolute'],
                                    ['0 0 1', '0 0 -1', '-1 0 0', '0 0 -1'])


@pytest.mark.parametrize('first', ['revolute', 'continuous'])
def test_fixed_base_urdf_whose_joint_1_turns_about_minus_z_moves_like_pinocchio(first):
    # Joint 1 of a fixed base is read on its own path (the ground before it): its sign
    # must be -1 too, or joint 1 turns the wrong way and every pose, twist and TF with it.
    _fixed_arm_moves_like_pinocchio(5, [first, 'revolute', 'prismatic', 'revolute'],
                                    ['0 0 -1', '0 0 1', '1 0 0', '0 0 1'])


def test_mobile_snake_relative_poses_match_pinocchio():
    text = snake(axes=['0 0 1', '0 0 -1', '0 0 -1', '0 0 1'])
    config = build_config({'chain.description': 'urdf', 'robot_description': text})
    q = np.array([0.3, -0.7, 0.4, 1.1])
    names = list(config.chain.joint_names)
    poses, _ = _pinocchio_frames(text, dict(zip(names, q)), dict.fromkeys(names, 0.0),
                                 config.chain.link_names)
    f = config.chain.forward_kinematics(np.array(config.description.joint_signs) * q).f
    # Chain poses are relative to g_b; pinocchio's to the root link's frame, f_1.
    relative = se2.compose(se2.inverse(f[0]), f)
    assert np.allclose(relative[:, :2], poses[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (relative[:, 2] - poses[:, 2]))), 0.0, atol=1e-12)


def _same_pose(a, b):
    return np.allclose(a[:, :2], b[:, :2], atol=1e-12) and np.allclose(
        np.angle(np.exp(1j * (a[:, 2] - b[:, 2]))), 0.0, atol=1e-12)


def test_joint_limits_bound_the_same_poses_as_pinocchio_reads_the_urdf_limits():
    """At each end of a joint's chain limits the arm is where pinocchio puts it at a URDF end."""
    pin = pytest.importorskip('pinocchio')
    lengths = [0.3, 0.2, 0.25, 0.15]
    kinds = [('revolute', '0 0 1', (-0.6, 0.9)), ('revolute', '0 0 -1', (-1.2, 0.5)),
             ('prismatic', '-1 0 0', (-0.05, 0.2)), ('continuous', '0 0 -1', None)]
    links = ''.join(_link(f'arm/link_{i + 1}', lengths[i], 0.5 + i) for i in range(4))
    joints = ''.join(_joint(f'arm/joint_{k + 1}', 'arm/base' if k == 0 else f'arm/link_{k}',
                            f'arm/link_{k + 1}', 0.0 if k == 0 else lengths[k - 1], kind, axis,
                            limits=limits)
                     for k, (kind, axis, limits) in enumerate(kinds))
    text = f'<robot name="arm"><link name="arm/base"/>{links}{joints}</robot>'
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'chain.base': 'fixed', 'body_frame.type': 'link',
                           'body_frame.link': 'arm/link_1'})
    chain, names = config.chain, list(config.chain.joint_names)
    assert config.description.joint_limits[3] is None   # continuous: no limits
    model = pin.buildModelFromXML(text)
    for j, (_, _, (low, high)) in enumerate(kinds[:3]):
        k = model.getJointId(names[j])
        assert (model.lowerPositionLimit[model.idx_qs[k]],
                model.upperPositionLimit[model.idx_qs[k]]) == (low, high)   # as written
        lower, upper = config.description.joint_limits[j]
        assert lower < upper, f'{names[j]}: limits ({lower}, {upper}) are not an interval'
        ends = []
        for alpha in (lower, upper):
            r = np.zeros(4)
            r[j] = alpha
            ends.append(chain.forward_kinematics(r).f)
        expected = [_pinocchio_frames(text, dict(zip(names, np.eye(4)[j] * q)),
                                      dict.fromkeys(names, 0.0), chain.link_names)[0]
                    for q in (low, high)]
        # The same two poses, in either order (-z and -x joints swap the ends).
        assert (_same_pose(ends[0], expected[0]) and _same_pose(ends[1], expected[1])) or (
            _same_pose(ends[0], expected[1]) and _same_pose(ends[1], expected[0])), \
            f"{names[j]}: the arm at its chain limits ({lower}, {upper}) is not pinocchio's at " \
            f'the URDF limits ({low}, {high})'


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
        assert config.body_frame.frame.link == 3
        assert config.description.joint_signs == ()   # no -z joint: nothing to negate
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
    'x axis': (snake(axes=['0 0 1', '1 0 0', '0 0 1', '0 0 1']),
               r"^joint 'snake/joint_2': revolute axis \(1.0, 0.0, 0.0\) is not parallel to "
               r"joint 'snake/joint_1''s: not planar \(in root link 'snake/link_1' they turn "
               r'about \(1.0, 0.0, 0.0\) and \(0.0, 0.0, 1.0\)\)$'),
    'tilted axis': (snake(axes=['0 0 1', '0 0 1', '0 0.1 1', '0 0 1']),
                    r"^joint 'snake/joint_3': revolute axis .* is not parallel to joint "
                    r"'snake/joint_1''s: not planar"),
    'missing axis': (snake(axes=['0 0 1', '0 0 1', '0 0 1', None]),
                     r"^joint 'snake/joint_4': revolute axis absent, so \(1, 0, 0\) is not "
                     'parallel'),
    'tilted prismatic': (snake(types=['revolute', 'prismatic', 'revolute', 'revolute'],
                               axes=['0 0 1', '1 0 1', '0 0 1', '0 0 1']),
                         r"^joint 'snake/joint_2': prismatic axis \(1.0, 0.0, 1.0\) is "
                         r'neither in the plane nor along its axis \(0.0, 0.0, 1.0\)'),
    'massless': (snake(masses=[0.0] * 5),
                 r"^links \['snake/link_1', .*\]: every <inertial> mass is 0 kg"),
    'negative mass': (snake(masses=[1.0, 1.0, -1.0, 1.0, 1.0]),
                      r"^link 'snake/link_3': inertial mass = -1.0 kg: must be >= 0$"),
    'mimic of nothing': (snake(sensors=False).replace(
        '<limit lower', '<mimic joint="ghost" multiplier="2"/><limit lower', 1),
        r"^joint 'snake/joint_1': <mimic joint='ghost'> names no joint of the URDF$"),
    'external entity': ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM '
                        '"file:///etc/hostname">]><robot name="r"><link name="a&x;"/></robot>',
                        r'^robot_description is not a valid URDF: .*external entity'),
    'entity bomb': ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
                    + ''.join(f'<!ENTITY {b} "{("&" + a + ";") * 10}">'
                              for a, b in zip('abcdefgh', 'bcdefghi'))
                    + ']><robot name="&i;"><link name="x"/></robot>',
                    r'^robot_description is not a valid URDF: '),
    'floating': (snake(types=['revolute', 'floating', 'revolute', 'revolute']),
                 r"^joint 'snake/joint_2': type 'floating' is not planar serial"),
    'planar': (snake(types=['planar', 'revolute', 'revolute', 'revolute']),
               r"^joint 'snake/joint_1': type 'planar' is not planar serial"),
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
    'zero axis': (snake(axes=['0 0 1', '0 0 0', '0 0 1', '0 0 1']),
                  r"^joint 'snake/joint_2': axis is zero$"),
    'non-finite origin': (snake(sensors=False).replace('origin xyz="0.25 0.0 0.0"',
                                                       'origin xyz="0.25 nan 0.0"', 1),
                          r"^joint 'snake/joint_2': origin xyz = \[0.25, nan, 0.0\]: must be "
                          'finite$'),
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
    assert isinstance(config.body_frame.frame, BodyFrame)
    assert np.allclose(config.body_frame.frame.weights, np.array(MASSES) / sum(MASSES))


@pytest.mark.parametrize('text, root', [
    (snake(axes=['0 0 1', '0 0 -1', '0 0 1', '0 0 -1']), 'snake/link_1'),
    ('kdl', 'kdl_dummy_root')])
def test_tf_to_the_urdf_root_hangs_robot_state_publishers_tree_on_the_node_frames(text, root):
    """
    Check that the URDF tree hung under beta at its root lands on the node's frames.

    tf.links = the URDF root: beta -> root on /tf, then the URDF's own root -> link_k
    (pinocchio, as robot_state_publisher would compute them) give the node's f_k.
    With merged links (kdl) the chain links' frames are those of their first links.
    """
    text = kdl_snake() if text == 'kdl' else text
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'tf.enabled': True, 'tf.links': root,
                           'publish.frames': ['proximal']})
    assert config.tf_links_frames() == [('proximal', 0, root)]
    names = list(config.chain.joint_names)
    q = np.array([0.4, -0.3, 0.9, 0.2])[:len(names)]
    pipeline = Pipeline(config)
    pipeline.body_twist(1.0, [0.0, 0.0, 0.0])
    update = pipeline.joint_state(1.0, names, q.tolist(), [0.0] * len(names))
    assert update.outcome == PUBLISHED
    message = messages.fill_tf(messages.tf_output(config), Time(sec=1), None, update.poses)
    (transform,) = message.transforms
    assert (transform.header.frame_id, transform.child_frame_id) == ('body', root)
    t = transform.transform
    beta_root = [t.translation.x, t.translation.y,
                 2.0 * math.atan2(t.rotation.z, t.rotation.w)]
    root_links, _ = _pinocchio_frames(text, dict(zip(names, q)), dict.fromkeys(names, 0.0),
                                      config.chain.link_names)
    hung = se2.compose(np.array(beta_root), root_links)
    f_beta = np.asarray(update.poses.f)
    assert np.allclose(hung[:, :2], f_beta[:, :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (hung[:, 2] - f_beta[:, 2]))), 0.0, atol=1e-12)


# -- refusal order: the decisive reason first -------------------------------------


def casadi_snake(axes=None, x=0.0, base_mass=False):
    """
    Return a URDF written like urdf2casadi's examples/urdf/snake_robot.urdf.

    16 cylinder links after a base_link, joint1..joint16 alternating about z and
    y, every origin at x (0 there), unit masses with centres of mass at z = 1
    (base_link's inertial commented out there).
    """
    axes = axes or ['0 0 1' if k % 2 == 0 else '0 1 0' for k in range(16)]
    names = ['base_link'] + [f'link{i}' for i in range(1, 17)]
    parts = ['<?xml version="1.0"?>', '<robot name="snake_robot">']
    for i, name in enumerate(names):
        inertial = '' if i == 0 and not base_mass else (
            '<inertial><mass value="1"/><origin rpy="0 0 0" xyz="0 0 1"/>'
            '<inertia ixx="1.0" ixy="0.0" ixz="0.0" iyy="1.0" iyz="0.0" izz="1.0"/></inertial>')
        parts.append(f'<link name="{name}"><visual><geometry><cylinder length="0.104" '
                     'radius="0.4285"/></geometry><origin rpy="0 0 0" xyz="0 0 0"/></visual>'
                     f'{inertial}</link>')
    for k in range(16):
        parts.append(f'<joint name="joint{k + 1}" type="revolute"><parent link="{names[k]}"/>'
                     f'<child link="{names[k + 1]}"/><origin rpy="0 0 0" xyz="{x} 0 0"/>'
                     f'<axis xyz="{axes[k]}"/><limit effort="300" velocity="1.0" '
                     'lower="-3.14" upper="3.14"/><dynamics damping="50" friction="1"/>'
                     '</joint>')
    parts.append('</robot>')
    return '\n'.join(parts)


def test_urdf2casadi_snake_is_refused_for_its_y_axes_not_its_zero_origins():
    pattern = (r"^joint 'joint2': revolute axis \(0.0, 1.0, 0.0\) is not parallel to joint "
               r"'joint1''s: not planar")
    with pytest.raises(ValueError, match=pattern):
        chain_description(casadi_snake())
    with pytest.raises(ValueError, match=r'^robot_description \(parameter\): ' + pattern[1:]):
        build_config({'chain.description': 'urdf', 'robot_description': casadi_snake()})
    # With its axes made planar every joint sits on the last: links of length 0 but the
    # last, whose frames are their URDF frames.
    stacked = chain_description(casadi_snake(axes=['0 0 1'] * 16), end_link_length=0.2)
    assert stacked.link_lengths == (0.0,) * 16 + (0.2,)
    assert [o[:2] for o in stacked.joint_origins] == [(0.0, 0.0)] * 16
    # A base_link without inertial is massless.
    massless = chain_description(casadi_snake(axes=['0 0 1'] * 16, x=0.2),
                                 end_link_length=0.2)
    assert massless.link_masses == (0.0,) + (1.0,) * 16
    d = chain_description(casadi_snake(axes=['0 0 1'] * 16, x=0.2, base_mass=True),
                          end_link_length=0.2)
    assert d.link_names == ('base_link',) + tuple(f'link{i}' for i in range(1, 17))
    assert d.link_lengths == pytest.approx([0.2] * 17)


def _one_joint(text, name, old, new):
    """Return text with old replaced by new inside one _joint()-made joint."""
    start = text.index(f'<joint name="{name}"')
    end = text.index('</joint>', start)
    assert old in text[start:end]
    return text[:start] + text[start:end].replace(old, new) + text[end:]


def _order_case(joint_3, old, new):
    """Return (link_1 of length 0 alone, that and a decisive change to joint_3)."""
    secondary = _one_joint(snake(sensors=False), 'snake/joint_1', '0.3 0.0 0.0', '0 0 0.05')
    return secondary, _one_joint(secondary, joint_3, old, new)


# A misplaced origin early in the chain, and a decisive reason later on.
ORDER = {
    'type': (_order_case('snake/joint_3', 'type="revolute"', 'type="floating"'),
             r"^joint 'snake/joint_3': type 'floating' is not planar serial"),
    'axis': (_order_case('snake/joint_4', '<axis xyz="0 0 1"/>', '<axis xyz="0 1 0"/>'),
             r"^joint 'snake/joint_4': revolute axis \(0.0, 1.0, 0.0\) is not parallel"),
    # A roll tilts joint_3's axis, and joint_4's with it, off joint_1's and joint_2's.
    'tilt': (_order_case('snake/joint_3', 'rpy="0 0 0"', 'rpy="0.3 0 0"'),
             r"^joint 'snake/joint_3': revolute axis \(0.0, 0.0, 1.0\) is not parallel to "
             r"joint 'snake/joint_1''s: not planar \(in root link 'snake/link_1' they turn "
             r'about \(0.0, -0.295520207, 0.955336489\) and \(0.0, 0.0, 1.0\)\)$'),
}


@pytest.mark.parametrize('case', sorted(ORDER))
def test_refusals_check_joint_kinds_and_axes_then_the_plane_then_the_offsets(case):
    (secondary, both), pattern = ORDER[case]
    with pytest.raises(ValueError, match=pattern):
        chain_description(both)
    # The early origin alone is taken: link_1 has length 0, exactly.
    description = chain_description(secondary)
    assert description.link_lengths[0] == 0.0
    assert description.joint_origins[0] == (0.0, 0.0, 0.0)


# -- fixed joints merged into chain links, inertials --------------------------------


def _inertial_xml(mass, xyz, rpy, tensor):
    ixx, ixy, ixz, iyy, iyz, izz = tensor
    return (f'<inertial><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" '
            f'rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" '
            f'izz="{izz}"/></inertial>')


def _body(name, inertial='', box=None):
    shape = '' if box is None else (
        f'<collision><origin xyz="{box / 2} 0 0" rpy="0 0 0"/><geometry><box size="{box} 0.08 '
        '0.06"/></geometry></collision>')
    return f'<link name="{name}">{shape}{inertial}</link>'


def _fixed(name, parent, child, xyz, rpy=(0.0, 0.0, 0.0)):
    return (f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/></joint>')


# Chain link 2's camera mount: (x, y, yaw) of camera_module in module_2.
MOUNT = (0.1, 0.02, 0.3)
MOUNT_LENGTH = 0.18   # chain link 2: module_2's frame to joint_2


def _after_mount(length, mount=MOUNT):
    """Return joint_2's (x, y, yaw) in camera_module that puts it at (length, 0, 0) of module_2."""
    x, y, yaw = mount
    c, s = math.cos(yaw), math.sin(yaw)
    # mount^-1 (length, 0, 0): rotate the remaining offset back by -yaw.
    dx, dy = length - x, -y
    return c * dx + s * dy, -s * dx + c * dy, -yaw


def kdl_snake(leaves=True, joint_2=None, mount=MOUNT, extra=''):
    """
    Return a snake as KDL-based and HEBI descriptions write it.

    A dummy root fixed to the real tail (kdl_dummy_root_to_tail), a camera module
    fixed between module_2 and joint_2, and leaves: a battery on the tail, an IMU
    on module_2, a camera optical frame (rolled and yawed, as REP 103 has it) on
    the camera module, each with an inertial.  Inertial origins are rotated about
    z, flipped by a roll of pi, or tilted with a tensor that stays planar.
    """
    joint_2 = _after_mount(MOUNT_LENGTH, mount) if joint_2 is None else joint_2
    parts = ['<robot name="kdl_snake">',
             _body('kdl_dummy_root'),
             _body('tail', _inertial_xml(1.1, (0.12, 0.01, 0.005), (0.0, 0.0, 0.4),
                                         (0.002, 0.0003, 0.0, 0.01, 0.0, 0.011)), box=0.3),
             _body('module_2', _inertial_xml(0.9, (0.07, -0.01, 0.0), (math.pi, 0.0, 0.0),
                                             (0.001, 0.0002, 0.0, 0.004, 0.0, 0.0045)), 0.1),
             _body('camera_module', _inertial_xml(0.25, (0.02, -0.01, 0.03), (0.0, 0.0, 0.2),
                                                  (0.0002, 0.0, 0.0, 0.0003, 0.0, 0.0004))),
             _body('module_3', _inertial_xml(0.8, (0.11, 0.0, 0.0), (0.0, 0.0, 0.0),
                                             (0.001, 0.0, 0.0, 0.003, 0.0, 0.0031)), 0.22),
             _body('head', _inertial_xml(0.6, (0.09, 0.005, 0.0), (0.0, 0.0, -0.7),
                                         (0.0008, -0.0001, 0.0, 0.002, 0.0, 0.0024)), 0.2),
             _fixed('kdl_dummy_root_to_tail', 'kdl_dummy_root', 'tail', (0.05, 0.0, 0.0)),
             _joint('joint_1', 'tail', 'module_2', 0.3),
             _fixed('cam_mount', 'module_2', 'camera_module', (mount[0], mount[1], 0.0),
                    (0.0, 0.0, mount[2])),
             _joint('joint_2', 'camera_module', 'module_3', joint_2[0], 'continuous', '0 0 -1',
                    y=joint_2[1], rpy=f'0 0 {joint_2[2]}'),
             _joint('joint_3', 'module_3', 'head', 0.22)]
    if leaves:
        parts += [
            _body('battery', _inertial_xml(0.3, (0.0, 0.0, -0.01), (0.0, 0.0, 0.0),
                                           (0.0001, 0.0, 0.0, 0.0002, 0.0, 0.00025))),
            _fixed('battery_mount', 'tail', 'battery', (0.15, -0.02, 0.02), (0.0, 0.0, 1.2)),
            _body('imu_link', _inertial_xml(0.03, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                                            (1e-6, 0.0, 0.0, 1e-6, 0.0, 2e-6))),
            _fixed('imu_joint', 'module_2', 'imu_link', (0.05, 0.01, 0.02)),
            # The optical frame: z forward, x right, y down; its tensor diag(p, q, r) is
            # planar in module_2's axes, with izz the optical iyy = q.
            _body('camera_optical_frame', _inertial_xml(0.02, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                                                        (3e-6, 0.0, 0.0, 5e-6, 0.0, 7e-6))),
            _fixed('camera_optical_joint', 'camera_module', 'camera_optical_frame',
                   (0.01, 0.0, 0.0), (-math.pi / 2, 0.0, -math.pi / 2))]
    parts += [extra, '</robot>']
    return '\n'.join(parts)


KDL_NAMES = ('kdl_dummy_root', 'module_2', 'module_3', 'head')


def test_fixed_joints_merge_into_chain_links_named_after_their_first_link():
    d = chain_description(kdl_snake())
    assert d.link_names == KDL_NAMES
    assert d.merged_links == (('kdl_dummy_root', 'tail', 'battery'),
                              ('module_2', 'camera_module', 'imu_link', 'camera_optical_frame'),
                              ('module_3',), ('head',))
    assert d.joint_names == ('joint_1', 'joint_2', 'joint_3')
    assert d.joint_signs == (1.0, -1.0, 1.0)
    # The dummy's offset and the tail's joint add up; the mount's offset, turned and back.
    assert d.link_lengths == pytest.approx([0.35, MOUNT_LENGTH, 0.22, 0.2], abs=1e-12)
    # Spine links sum, leaves are left out (no momentum model): the dummy has no mass.
    assert d.link_masses == pytest.approx([1.1, 0.9 + 0.25, 0.8, 0.6], abs=1e-15)


def _pinocchio_model(text):
    """Return pinocchio's model of a mobile URDF: a planar root joint (x, y, cos, sin)."""
    pin = pytest.importorskip('pinocchio')
    return pin, pin.buildModelFromXML(text, pin.JointModelPlanar())


def _pinocchio_q(pin, model, values):
    """Return pinocchio's q for URDF joint values by name (continuous: cos, sin)."""
    q = pin.neutral(model)
    for k in range(2, model.njoints):
        iq, value = model.idx_qs[k], values[model.names[k]]
        if model.nqs[k] == 2:
            q[iq:iq + 2] = math.cos(value), math.sin(value)
        else:
            q[iq] = value
    return q


def _pose_of(M):
    return np.array([M.translation[0], M.translation[1],
                     math.atan2(M.rotation[1, 0], M.rotation[0, 0])])


def _same_poses(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert np.allclose(a[..., :2], b[..., :2], atol=1e-12)
    assert np.allclose(np.angle(np.exp(1j * (a[..., 2] - b[..., 2]))), 0.0, atol=1e-12)


@pytest.mark.parametrize('seed', range(3))
def test_merged_chain_frames_are_robot_state_publishers(seed):
    """Chain link frames equal pinocchio's link frames; merged links hang off them by hand."""
    text = kdl_snake()
    config = build_config({'chain.description': 'urdf', 'robot_description': text})
    chain = config.chain
    q = np.random.default_rng(seed).uniform(-2.0, 2.0, 3)
    pin, model = _pinocchio_model(text)
    data = model.createData()
    pin.framesForwardKinematics(model, data, _pinocchio_q(pin, model, dict(zip(
        chain.joint_names, q))))
    f = chain.forward_kinematics(np.array(config.description.joint_signs) * q).f
    relative = se2.compose(se2.inverse(f[0]), f)   # pinocchio's root is f_1, at the origin
    _same_poses(relative, [_pose_of(data.oMf[model.getFrameId(name)]) for name in KDL_NAMES])
    # robot_state_publisher composes each fixed joint's origin onto its parent's frame.
    x, y, yaw = MOUNT
    c, s = math.cos(relative[1, 2]), math.sin(relative[1, 2])
    camera = [relative[1, 0] + c * x - s * y, relative[1, 1] + s * x + c * y,
              relative[1, 2] + yaw]
    _same_poses(camera, _pose_of(data.oMf[model.getFrameId('camera_module')]))
    tail = [relative[0, 0] + 0.05, relative[0, 1], relative[0, 2]]
    _same_poses(tail, _pose_of(data.oMf[model.getFrameId('tail')]))


def _pinocchio_inertias(text, names):
    """Return pinocchio's (mass, centre of mass x y, izz about it) of each chain link's body."""
    pin, model = _pinocchio_model(text)
    # Link 1's body is the root joint's; link i's the body of the joint that moves it.
    joints = [1] + [model.getJointId(name) for name in names]
    bodies = [model.inertias[k] for k in joints]
    return (np.array([b.mass for b in bodies]), np.array([b.lever[:2] for b in bodies]),
            np.array([b.inertia[2, 2] for b in bodies]))


def test_centres_of_mass_off_a_segment_at_an_angle_are_pinocchios_in_g():
    # Joints off x (phi_i != 0) and one at its parent's origin (a link of length 0): the
    # offset of link i's centre of mass c from its medial frame, in g_i, is g_i^-1 c with
    # g_i = f_i (0, 0, phi_i)(l_i / 2, 0, 0), phi_i and l_i written here from the origins
    # and c pinocchio's lever of the body in f_i (the joint's frame).
    origins = [(0.3, 0.12, 0.4), (0.0, 0.0, -0.7), (-0.2, 0.25, 1.1)]
    coms = [(0.1, 0.05), (-0.04, 0.02), (0.2, -0.1), (0.15, 0.03)]
    parts = ['<?xml version="1.0"?>', '<robot name="bent">']
    for i, (x, y) in enumerate(coms):
        parts.append(f'<link name="l{i}"><inertial><origin xyz="{x} {y} 0"/><mass value="1"/>'
                     '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="0.5"/></inertial>'
                     '</link>')
    for k, (x, y, theta) in enumerate(origins):
        parts.append(f'<joint name="j{k}" type="revolute"><parent link="l{k}"/>'
                     f'<child link="l{k + 1}"/><origin xyz="{x} {y} 0" rpy="0 0 {theta}"/>'
                     '<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>'
                     '</joint>')
    text = '\n'.join(parts + ['</robot>'])
    d = chain_description(text, end_link_length=0.4)
    _, levers, _ = _pinocchio_inertias(text, d.joint_names)
    expected = []
    for i, c in enumerate(levers):
        x, y = origins[i][:2] if i < len(origins) else (0.4, 0.0)
        phi, length = math.atan2(y, x), math.hypot(x, y)
        g = np.array([[math.cos(phi), -math.sin(phi), 0.5 * length * math.cos(phi)],
                      [math.sin(phi), math.cos(phi), 0.5 * length * math.sin(phi)],
                      [0.0, 0.0, 1.0]])
        expected.append((np.linalg.inv(g) @ np.array([c[0], c[1], 1.0]))[:2])
    assert d.link_lengths[1] == 0.0
    np.testing.assert_allclose(d.com_offsets, expected, rtol=0.0, atol=1e-15)
    momentum = momentum_inertials(d, 'floating')
    np.testing.assert_allclose(momentum.com_offsets, expected, rtol=0.0, atol=1e-15)


def test_merged_inertials_are_pinocchios_spine_without_leaves_momentum_with():
    d = chain_description(kdl_snake())
    # pinocchio merges every link fixed to a body, so leaves-free URDF -> spine sums.
    masses, coms, izz = _pinocchio_inertias(kdl_snake(leaves=False), d.joint_names)
    assert np.allclose(d.link_masses, masses, rtol=1e-14, atol=0)
    assert np.allclose(d.link_coms, coms, rtol=0, atol=1e-15)
    assert np.allclose(d.link_inertias, izz, rtol=1e-12, atol=0)
    assert np.allclose(d.com_offsets, coms - np.stack([np.array(d.link_lengths) / 2,
                                                       np.zeros(4)], -1), atol=1e-15)
    momentum = momentum_inertials(d, 'floating')
    masses, coms, izz = _pinocchio_inertias(kdl_snake(), d.joint_names)
    assert np.allclose(momentum.link_masses, masses, rtol=1e-14, atol=0)
    assert np.allclose(momentum.link_coms, coms, rtol=0, atol=1e-15)
    assert np.allclose(momentum.link_inertias, izz, rtol=1e-12, atol=0)
    assert momentum.link_masses[0] == pytest.approx(1.1 + 0.3, abs=1e-15)   # the battery
    # The optical frame's tensor diag(p, q, r) turned onto module_2's axes: izz = q.
    optical = [r for r in d.inertials[1] if r.link == 'camera_optical_frame'][0]
    assert optical.leaf and optical.tensor[2][2] == pytest.approx(5e-6, abs=1e-20)
    assert np.allclose(np.array(optical.tensor)[[0, 1], [2, 2]], 0.0, atol=1e-20)


@pytest.mark.parametrize('seed', range(3))
def test_momentum_inertials_give_pinocchios_centre_of_mass_and_locked_inertia(seed):
    """
    Check the chain's centre of mass and locked inertia against pinocchio's.

    pinocchio's centerOfMass and the planar root's block of its CRBA (velocity
    (v_x, v_y, omega) of the root frame f_1) come from its own parser and its
    composite rigid-body recursion; ours from the extracted masses, centres of
    mass and izz placed at the chain's frames f_i: M_1 = sum X_i^T M_i X_i with
    X_i the map from f_1's body twist to f_i's, M_i the planar inertia in f_i.
    """
    text = kdl_snake()
    config = build_config({'chain.description': 'urdf', 'robot_description': text})
    momentum = momentum_inertials(chain_description(text), 'floating')
    q = np.random.default_rng(10 + seed).uniform(-2.0, 2.0, 3)
    pin, model = _pinocchio_model(text)
    data = model.createData()
    q_pin = _pinocchio_q(pin, model, dict(zip(config.chain.joint_names, q)))
    f = config.chain.forward_kinematics(np.array(config.description.joint_signs) * q).f
    f = se2.compose(se2.inverse(f[0]), f)   # in f_1, pinocchio's root frame at q_root = 0
    m = np.array(momentum.link_masses)
    c, s = np.cos(f[:, 2]), np.sin(f[:, 2])
    cx, cy = np.array(momentum.link_coms).T
    com_world = np.stack([f[:, 0] + c * cx - s * cy, f[:, 1] + s * cx + c * cy], -1)
    expected_com = pin.centerOfMass(model, data, q_pin)[:2]
    assert np.allclose(m @ com_world / m.sum(), expected_com, atol=1e-14)
    crba = pin.crba(model, data, q_pin)
    crba = np.triu(crba) + np.triu(crba, 1).T   # pinocchio fills the upper triangle
    locked = np.zeros((3, 3))
    for i in range(4):
        x, y, theta = f[i]
        # f_i's body twist from f_1's: Ad_{f_i}^-1, Ad_g = [[R, (y, -x)], [0, 1]].
        Ad = np.array([[math.cos(theta), -math.sin(theta), y],
                       [math.sin(theta), math.cos(theta), -x], [0.0, 0.0, 1.0]])
        X = np.linalg.inv(Ad)
        mi, (ax, ay), izz = m[i], momentum.link_coms[i], momentum.link_inertias[i]
        M_i = np.array([[mi, 0.0, -mi * ay], [0.0, mi, mi * ax],
                        [-mi * ay, mi * ax, izz + mi * (ax * ax + ay * ay)]])
        locked += X.T @ M_i @ X
    assert np.allclose(locked, crba[:3, :3], rtol=0, atol=1e-14)


def test_mounts_that_do_not_cancel_give_joint_origins_off_x_or_turned():
    # joint_2 on camera_module's own x axis, the mount 0.02 m off module_2's.
    d = chain_description(kdl_snake(mount=(0.1, 0.02, 0.0), joint_2=(0.08, 0.0, 0.0)))
    assert d.joint_origins[1] == pytest.approx((0.18, 0.02, 0.0), abs=1e-15)
    assert d.link_lengths[1] == pytest.approx(math.hypot(0.18, 0.02), abs=1e-15)
    # On module_2's x axis, but the mount's yaw not taken back: link 3 turned at zero.
    x, y, _ = _after_mount(MOUNT_LENGTH, (0.1, 0.0, 0.3))
    d = chain_description(kdl_snake(mount=(0.1, 0.0, 0.3), joint_2=(x, y, 0.0)))
    assert d.joint_origins[1] == pytest.approx((MOUNT_LENGTH, 0.0, 0.3), abs=1e-15)
    # Behind: a link pointing back along -x.
    d = chain_description(kdl_snake(mount=(0.1, 0.0, 0.0), joint_2=(-0.2, 0.0, 0.0)))
    assert d.joint_origins[1] == pytest.approx((-0.1, 0.0, 0.0), abs=1e-15)
    assert d.segment_angles()[1] == pytest.approx(math.pi)
    # Without the yaw, the mount's offsets along x simply add: the seeds' layout.
    d = chain_description(kdl_snake(mount=(0.1, 0.0, 0.0), joint_2=(0.07, 0.0, 0.0)))
    assert d.joint_origins is None and d.link_lengths[1] == pytest.approx(0.17, abs=1e-15)


def test_tilted_fixed_mount_tilts_the_joints_after_it_out_of_parallel():
    tilted = kdl_snake().replace('<origin xyz="0.1 0.02 0.0" rpy="0.0 0.0 0.3"/>',
                                 '<origin xyz="0.1 0.02 0.0" rpy="0.2 0.0 0.3"/>')
    with pytest.raises(ValueError, match=r"^joint 'joint_2': continuous axis \(0.0, 0.0, -1.0\) "
                                         r"is not parallel to joint 'joint_1''s: not planar"):
        chain_description(tilted)


# -- what a momentum model refuses ----------------------------------------------------


def _without_inertial(text, link):
    start = text.index(f'<link name="{link}">')
    end = text.index('</link>', start)
    cut = text[start:end]
    return text[:start] + cut[:cut.index('<inertial>')] + text[end:]


def _tilted_tensor(text):
    # module_3's inertial pitched by 0.4: its anisotropic tensor's axes leave the plane.
    return text.replace('<inertial><origin xyz="0.11 0.0 0.0" rpy="0.0 0.0 0.0"/>',
                        '<inertial><origin xyz="0.11 0.0 0.0" rpy="0.0 0.4 0.0"/>')


MOMENTUM_REFUSALS = {
    'tilted tensor': (_tilted_tensor(kdl_snake()),
                      r"^link 'module_3': <inertial> principal axes are turned out of the plane "
                      r"\(ixz = 0.000753224, iyz = 0.0 kg m\^2 in the axes of link 'module_3'\):"
                      ' physics.model floating needs z to be a principal axis$'),
    'tilted leaf': (kdl_snake().replace(
        '<origin xyz="0.15 -0.02 0.02" rpy="0.0 0.0 1.2"/>',
        '<origin xyz="0.15 -0.02 0.02" rpy="1.2 0.0 0.0"/>'),
        r"^link 'battery': <inertial> principal axes are turned out of the plane \(.*in the "
        r"axes of link 'kdl_dummy_root'\)"),
}


@pytest.mark.parametrize('case', sorted(MOMENTUM_REFUSALS))
def test_momentum_models_refuse_what_they_cannot_use_in_one_line(case):
    text, pattern = MOMENTUM_REFUSALS[case]
    with pytest.raises(ValueError, match=pattern) as error:
        chain_description(text, momentum='floating')
    assert '\n' not in str(error.value)


def test_the_pitched_tensor_is_refused_by_its_product_not_by_its_rpy():
    # Refused above: the products are those of R I R^T for R = Ry(0.4), by hand.
    R = _hand_rotation(0.0, 0.4, 0.0)
    expected = R @ np.diag([0.001, 0.003, 0.0031]) @ R.T
    record = chain_description(_tilted_tensor(kdl_snake())).inertials[2][0]
    assert np.allclose(record.tensor, expected, rtol=0, atol=1e-18)
    # A tensor symmetric about the pitch axis (ixx = izz) has no product: accepted.
    text = _tilted_tensor(kdl_snake()).replace(
        'ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.003" iyz="0.0" izz="0.0031"',
        'ixx="0.0031" ixy="0.0" ixz="0.0" iyy="0.003" iyz="0.0" izz="0.0031"')
    izz = momentum_inertials(chain_description(text), 'floating').link_inertias[2]
    assert izz == pytest.approx(0.0031, rel=1e-12)
    # A leaf-only inertial is enough under a momentum model, not for the spine masses.
    only_leaf = kdl_snake(extra=_body('head_lamp', _inertial_xml(
        0.1, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1e-5, 0.0, 0.0, 1e-5, 0.0, 1e-5)))
        + _fixed('lamp_mount', 'head', 'head_lamp', (0.2, 0.0, 0.0)))
    only_leaf = _without_inertial(only_leaf, 'head')
    assert chain_description(only_leaf).link_masses[3] == 0.0   # massless on the spine
    rigid = chain_description(only_leaf, momentum='perfect_fluid')
    assert rigid.link_masses[3] == 0.1 and rigid.link_coms[3] == pytest.approx((0.2, 0.0))
    # Under a momentum model link_masses are the rigid bodies', leaves included.
    assert rigid.link_masses == momentum_inertials(rigid, 'perfect_fluid').link_masses
    assert rigid.link_masses[0] == pytest.approx(1.1 + 0.3, abs=1e-15)


def test_a_momentum_model_checks_the_urdf_inertials_through_the_parameters():
    values = {'chain.description': 'urdf', 'physics.model': 'floating'}
    with pytest.raises(ValueError, match=r"^robot_description \(parameter\): link 'module_3': "
                                         '<inertial> principal axes are turned out'):
        build_config({**values, 'robot_description': _tilted_tensor(kdl_snake())})


def _with_mass(text, link, mass):
    start = text.index(f'<link name="{link}">')
    end = text.index('</link>', start)
    cut = text[start:end]
    m = cut.index('<mass value="')
    close = cut.index('"/>', m)
    return text[:start] + cut[:m] + f'<mass value="{mass}' + cut[close:] + text[end:]


MODULE_3_INERTIA = 'ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.003" iyz="0.0" izz="0.0031"'
MERGED_REFUSALS = {
    'negative merged mass': (_with_mass(kdl_snake(), 'camera_module', -0.25),
                             r"^link 'camera_module': inertial mass = -0.25 kg: must be "
                             '>= 0$'),
    'non-finite inertia': (kdl_snake().replace(MODULE_3_INERTIA, MODULE_3_INERTIA.replace(
        'izz="0.0031"', 'izz="nan"')), r"^link 'module_3': <inertia> ixx .. izz must be finite$"),
    'negative izz': (kdl_snake().replace(MODULE_3_INERTIA, MODULE_3_INERTIA.replace(
        'izz="0.0031"', 'izz="-0.001"')),
        r"^link 'module_3': inertial izz = -0.001 kg m\^2 \(in its chain link's axes\): "
        'must be >= 0$'),
}


def test_links_without_inertial_or_mass_are_massless():
    """A URDF link without <inertial> (or of mass 0) weighs nothing; its chain link may too."""
    assert chain_description(_with_mass(kdl_snake(), 'tail', 0.0)).link_masses[0] >= 0.0
    both = _with_mass(_with_mass(kdl_snake(), 'module_2', 0.0), 'camera_module', 0.0)
    assert chain_description(both).link_masses[1] == 0.0
    partial = _without_inertial(_without_inertial(kdl_snake(leaves=False), 'module_2'),
                                'camera_module')
    d = chain_description(partial)
    assert d.link_masses[1] == 0.0 and all(m > 0.0 for k, m in enumerate(d.link_masses)
                                           if k != 1)
    config = build_config({'chain.description': 'urdf', 'robot_description': partial})
    assert config.body_frame.frame.weights[1] == 0.0
    assert config.body_frame.frame.weights.sum() == pytest.approx(1.0)
    # Under a momentum model too: the others' locked inertia is not singular.
    floating = build_config({'chain.description': 'urdf', 'robot_description': partial,
                             'physics.model': 'floating'})
    assert floating.physics.model.masses[1] == 0.0 and floating.physics.model.inertias[1] == 0.0


@pytest.mark.parametrize('case', sorted(MERGED_REFUSALS))
def test_merged_inertial_refusals_name_the_urdf_link_in_one_line(case):
    text, pattern = MERGED_REFUSALS[case]
    with pytest.raises(ValueError, match=pattern):
        chain_description(text)
    with pytest.raises(ValueError, match=r'^robot_description \(parameter\): ' + pattern[1:]):
        build_config({'chain.description': 'urdf', 'robot_description': text})


def test_ground_mount_tilted_on_the_way_to_joint_1_tilts_the_plane():
    text = ('<robot name="arm"><link name="world"/><link name="base_link"/>'
            + _fixed('world_to_base', 'world', 'base_link', (0.5, 0.2, 0.7), (0.0, 0.3, 0.0))
            + _link('upper', 0.4, 2.0) + _joint('shoulder', 'base_link', 'upper', 0.0)
            + '</robot>')
    d = chain_description(text, base='fixed')
    assert d.axis == pytest.approx((math.sin(0.3), 0.0, math.cos(0.3)), abs=1e-15)
    # Taken back by the shoulder's origin, the axis is the root's z.
    text = text.replace('<origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>',
                        '<origin xyz="0.0 0.0 0.0" rpy="0 -0.3 0"/>')
    d = chain_description(text, base='fixed')
    assert d.link_names == ('upper',) and d.axis == pytest.approx((0.0, 0.0, 1.0), abs=1e-15)


def test_last_link_without_geometry_takes_the_length_of_the_links_fixed_to_it():
    shell = (_body('head_shell', box=0.16)
             + _fixed('head_shell_joint', 'head', 'head_shell', (0.03, 0.0, 0.0)))
    text = kdl_snake(extra=shell).replace(
        '<collision><origin xyz="0.1 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.08 0.06"/>'
        '</geometry></collision>', '')
    assert chain_description(text).link_lengths[-1] == pytest.approx(0.19, abs=1e-15)
    # With its own geometry, the head's length is its own.
    assert chain_description(kdl_snake(extra=shell)).link_lengths[-1] == pytest.approx(0.2)


# -- a last link without length; frame names -----------------------------------------


def test_a_last_link_without_length_publishes_its_urdf_frame_and_waits_for_the_rest():
    text = snake(geometry='mesh', sensors=False)
    values = {'chain.description': 'urdf', 'robot_description': text,
              'publish.frames': ['proximal', 'medial', 'distal'], 'body_frame.type': 'link',
              'body_frame.link': 'snake/link_1'}
    config = build_config(values)
    last = 'snake/link_5'
    frames = [frame for _, _, frame in config.link_topics()]
    assert last in frames
    assert f'{last}_medial' not in frames and f'{last}_distal' not in frames
    assert 'snake/link_4_medial' in frames and 'snake/link_4_distal' in frames
    (notice,) = config.notices
    assert notice.startswith(f"robot_description: link '{last}' (the last) has no length")
    assert 'chain.end_link_length' in notice and '\n' not in notice
    pipeline = Pipeline(config)
    pipeline.body_twist(1.0, [0.1, 0.0, 0.2])
    names = list(config.chain.joint_names)
    update = pipeline.joint_state(1.0, names, [0.1, 0.2, 0.3, 0.4], [0.5] * 4)
    assert update.outcome == PUBLISHED and len(update.links.f[-1]) == 6
    # What needs the length is refused, naming the parameter.
    for extra, what in (({'body_frame.type': 'com_mean'}, 'body_frame.type = com_mean'),
                        ({'body_frame.link': last, 'body_frame.point': 'medial'},
                         'body_frame.type = link at its medial point'),
                        ({'twist.source': 'connection'}, 'the physics model'),
                        ({'publish.markers': True}, 'publish.markers = true')):
        with pytest.raises(ValueError, match=r'^chain.end_link_length = 0: ' + what) as error:
            build_config({**values, **extra})
        assert str(error.value).endswith('set chain.end_link_length')
    # Given, everything comes.
    config = build_config({**values, 'chain.end_link_length': 0.3, 'body_frame.type': 'com_mean'})
    assert f'{last}_distal' in [frame for _, _, frame in config.link_topics()]
    assert config.notices == ()


def test_frame_names_tell_urdf_frames_from_the_chains_own():
    text = snake(sensors=False)
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'publish.frames': ['proximal', 'medial', 'distal'],
                           'frame_prefix': 'r1/'})
    link_ids, _ = frame_ids(config)
    assert link_ids['snake/link_2'] == 'r1/snake/link_2'            # the URDF frame
    assert link_ids['snake/link_2_medial'] == 'r1/snake/link_2_medial'
    assert link_ids['snake/link_2_distal'] == 'r1/snake/link_2_distal'
    # TF: never a URDF frame, only the chain's own.
    tf = build_config({'chain.description': 'urdf', 'robot_description': text,
                       'publish.frames': ['proximal', 'medial'], 'tf.enabled': True})
    assert {frame for _, _, frame in tf.tf_links_frames()} == {
        f'snake/link_{i}_medial' for i in range(1, 6)}
    with pytest.raises(ValueError, match=r"^tf.links = 'snake/link_2': with chain.description "
                                         r"urdf only the URDF root 'snake/link_1'"):
        build_config({'chain.description': 'urdf', 'robot_description': text,
                      'tf.enabled': True, 'tf.links': 'snake/link_2'})
    # A URDF link that has a chain frame's name is refused when that frame is published.
    taken = snake(sensors=False, extra='<link name="snake/link_3_distal"/>' + _joint(
        'snake/tip', 'snake/link_3', 'snake/link_3_distal', 0.25, 'fixed', None))
    build_config({'chain.description': 'urdf', 'robot_description': taken})
    with pytest.raises(ValueError, match=r"^publish.frames: distal frame 'snake/link_3_distal' "
                                         r"of link 'snake/link_3' has the name of a URDF link"):
        build_config({'chain.description': 'urdf', 'robot_description': taken,
                      'publish.frames': ['distal']})
    # From parameters, names mean what they meant.
    plain = build_config({'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1, 1],
                          'chain.joint_names': ['j'],
                          'publish.frames': ['proximal', 'medial', 'distal']})
    assert [frame for _, _, frame in plain.link_topics()] == [
        'a_proximal', 'b_proximal', 'a', 'b', 'a_distal', 'b_distal']

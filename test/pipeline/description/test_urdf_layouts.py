"""
Generated URDF layouts: every URDF frame's published twist is pinocchio's.

hypothesis writes planar serial URDFs the way robot descriptions come: joint
origins off the link's x axis and turned about the axis, heights along it,
fixed mounts (some rolled by pi, flipping the axis), the whole plane tilted by
the first origin, axes written +-z, prismatic joints in the plane in any
direction and along the axis (a quill), mimic joints following a leader, and
sensor leaves at any rpy.  pinocchio reads the same text with its own parser;
at random positions and rates (and a random body twist for a mobile chain)
every chain link's URDF frame twist matches its LOCAL frame velocity, all six
components, to 1e-9.
"""

import math

from hypothesis import assume, given, strategies as st
import numpy as np

from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.description.urdf import chain_description
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from support import urdf_oracle
from support.strategies import PROPERTY_SETTINGS

LIMIT = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'
numbers = st.floats(-0.4, 0.4, allow_nan=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)


def _joint(name, kind, parent, child, xyz, rpy, axis=None, mimic=None):
    mimic = '' if mimic is None else (f'<mimic joint="{mimic[0]}" multiplier="{mimic[1]}" '
                                      f'offset="{mimic[2]}"/>')
    axis = '' if axis is None else f'<axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>'
    limit = LIMIT if kind in ('revolute', 'prismatic') else ''
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" '
            f'rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>{axis}{mimic}{limit}</joint>')


def _link(name, mass):
    return (f'<link name="{name}"><inertial><origin xyz="0.05 0.01 0.02"/>'
            f'<mass value="{mass}"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" '
            'iyz="0" izz="0.003"/></inertial></link>')


@st.composite
def layouts(draw):
    """Return (URDF text, chain.base) of a planar serial chain written as robots are."""
    n = draw(st.integers(1, 4))
    tilt = draw(st.sampled_from([(0.0, 0.0), (math.pi / 2, 0.0), (0.0, math.pi / 2),
                                 (0.4, -0.7)]))
    parts, parent, index, joints = ['<robot name="layout">', _link('root', 1.0)], 'root', 0, []
    for k in range(n):
        # A fixed mount before the joint: a height, a turn, perhaps a roll of pi.
        if draw(st.booleans()):
            index += 1
            roll = draw(st.sampled_from([0.0, math.pi]))
            parts += [_link(f'mount{index}', 0.2), _joint(
                f'mount_joint{index}', 'fixed', parent, f'mount{index}',
                (draw(numbers), draw(numbers), draw(numbers)), (roll, 0.0, draw(angles)))]
            parent = f'mount{index}'
        # The chain joint, its origin a planar pose with a height, well away from the last
        # or (r = 0) at the previous frame's origin in the plane: a link of length 0 if no
        # mount moved it.
        r, heading = draw(st.just(0.0) | st.floats(0.1, 0.5)), draw(angles)
        xyz = (r * math.cos(heading), r * math.sin(heading), draw(numbers))
        roll = draw(st.sampled_from([0.0, math.pi]))
        rpy = (*tilt, draw(angles)) if k == 0 else (roll, 0.0, draw(angles))
        kind = draw(st.sampled_from(['revolute', 'continuous', 'prismatic']))
        if kind == 'prismatic':
            a = draw(angles)
            axis = (math.cos(a), math.sin(a), 0.0)
        else:
            axis = (0.0, 0.0, draw(st.sampled_from([1.0, -1.0])))
        mimic = None
        if joints and draw(st.integers(0, 3)) == 0:
            mimic = (draw(st.sampled_from(joints)), draw(st.floats(-2.0, 2.0)),
                     draw(st.floats(-0.5, 0.5)))
        child = f'link{k + 1}'
        parts += [_link(child, 0.5 + k),
                  _joint(f'joint{k + 1}', kind, parent, child, xyz, rpy, axis, mimic)]
        joints.append(f'joint{k + 1}')
        parent = f'link{k + 1}'
        # A quill after it: a prismatic joint along the axis, then the chain goes on.
        if draw(st.integers(0, 3)) == 0:
            parts += [_link(f'quill{k + 1}', 0.1), _joint(
                f'quill_joint{k + 1}', 'prismatic', parent, f'quill{k + 1}',
                (0.0, 0.0, draw(numbers)), (0.0, 0.0, draw(angles)),
                (0.0, 0.0, draw(st.sampled_from([1.0, -1.0]))))]
            parent = f'quill{k + 1}'
    # A sensor leaf at any rpy on the last link.
    parts += ['<link name="sensor"/>', _joint('sensor_joint', 'fixed', parent, 'sensor',
                                              (0.1, 0.0, 0.05), (draw(angles), draw(angles),
                                                                 draw(angles))), '</robot>']
    return '\n'.join(parts), draw(st.sampled_from(['fixed', 'mobile']))


def _values(model, mimics, rng):
    """Return URDF q and v by joint name, mimic joints following their leaders."""
    names = urdf_oracle.movable_joints(model)
    q = {name: float(rng.uniform(-1.5, 1.5)) for name in names}
    v = {name: float(rng.uniform(-2.0, 2.0)) for name in names}
    for mimic in mimics:
        q[mimic.joint] = mimic.multiplier * q[mimic.leader] + mimic.offset
        v[mimic.joint] = mimic.multiplier * v[mimic.leader]
    return q, v


@PROPERTY_SETTINGS
@given(layouts(), st.integers(0, 2 ** 32 - 1))
def test_generated_layouts_publish_pinocchios_frame_twists(layout, seed):
    text, base = layout
    # Two chain joints at one point of the plane make a link of length 0: taken.
    description = chain_description(text, base)
    config = build_config({'chain.description': 'urdf', 'robot_description': text,
                           'chain.base': base, 'chain.end_link_length': 0.2,
                           'publish.frames': ['proximal'], 'body_frame.type': 'link',
                           'body_frame.link': description.link_names[0],
                           'body_frame.point': 'proximal'})
    model = urdf_oracle.model(text, base == 'mobile')
    rng = np.random.default_rng(seed)
    q, v = _values(model, description.mimics, rng)
    mimicked = {m.joint for m in description.mimics}
    sent = [name for name in q if name not in mimicked]   # mimic joints come from leaders
    pipeline = Pipeline(config)
    if base == 'mobile':
        pipeline.body_twist(1.0, rng.uniform(-1.0, 1.0, 3).tolist())
    update = pipeline.joint_state(1.0, sent, [q[n] for n in sent], [v[n] for n in sent])
    assert update.outcome == PUBLISHED, update.reason
    ours = dict(zip(config.chain.link_names, update.links.f))
    root = ours[config.chain.link_names[0]] if base == 'mobile' else None
    theirs = urdf_oracle.frame_velocities(model, q, v, list(ours), root)
    for frame, twist in ours.items():
        assert np.allclose(twist, theirs[frame], rtol=0.0, atol=1e-9), (frame, twist,
                                                                        theirs[frame])


@PROPERTY_SETTINGS
@given(layouts(), st.integers(0, 2 ** 32 - 1))
def test_the_readable_frame_twist_is_the_lift_the_pipeline_uses(layout, seed):
    """urdf_frames.frame_twist (one frame, plain Python) = L xi + a R^T n (all frames, numpy)."""
    from planar_kinematics.pipeline.description.urdf_frames import frame_twist, lift_matrix
    text, base = layout
    try:
        frames = chain_description(text, base).frames
    except ValueError:
        assume(False)
    rng = np.random.default_rng(seed)
    for frame in frames:
        xi, a = rng.normal(size=3), float(rng.normal())
        L = lift_matrix(frame)
        expected = L @ xi + a * np.concatenate([L[3:, 2], np.zeros(3)])
        assert np.allclose(frame_twist(frame, xi, a), expected, rtol=0.0, atol=1e-14)

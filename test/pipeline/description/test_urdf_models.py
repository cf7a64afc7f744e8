"""
A URDF chain laid out off x is the same chain as its YAML with chain.joint_origins.

The URDF below is written as a robot description would be: a KDL-style dummy
root at z = 0.05, joint origins off each link's x axis and turned about z,
heights along z, its last link's length from a box, inertials at each joint-to-
joint segment's midpoint.  The YAML names the same numbers by hand
(``chain.joint_origins``, ``chain.link_masses``, ``chain.link_inertias``).
The physics models' outputs through the pipeline (twist.source connection),
the constraint curvature and a swum gait agree to the last bits.
"""

import math

import numpy as np
from planar_kinematics.locomotion.curvature import constraint_curvature
from planar_kinematics.locomotion.gait import ellipse
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest

# Joint i's (x, y, yaw) in link i's frame, and its height.
ORIGINS = [(0.30, 0.05, 0.20), (0.25, -0.04, -0.30), (0.20, 0.00, 0.10)]
HEIGHTS = [0.02, -0.01, 0.03]
LAST = 0.18
MASSES = [1.2, 0.9, 0.8, 0.6]
IZZ = [0.011, 0.006, 0.004, 0.002]
NAMES = ['tail', 'mid_1', 'mid_2', 'head']


def _inertial(mass, izz, x, y):
    return (f'<inertial><origin xyz="{x} {y} 0.01" rpy="0 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="{izz}"/>'
            '</inertial>')


def urdf():
    """Return the snake's URDF text, with an XML declaration naming its encoding."""
    parts = ['<?xml version="1.0" encoding="utf-8"?>', '<robot name="bent_snake">',
             '<link name="kdl_dummy_root"/>',
             '<joint name="kdl_dummy_root_to_tail" type="fixed"><parent link="kdl_dummy_root"/>'
             '<child link="tail"/><origin xyz="0 0 0.05" rpy="0 0 0"/></joint>']
    for i, name in enumerate(NAMES):
        x, y = (ORIGINS[i][0] / 2, ORIGINS[i][1] / 2) if i < 3 else (LAST / 2, 0.0)
        box = ('<collision><origin xyz="0.09 0 0"/><geometry><box size="0.18 0.05 0.05"/>'
               '</geometry></collision>') if i == 3 else ''
        parts.append(f'<link name="{name}">{_inertial(MASSES[i], IZZ[i], x, y)}{box}</link>')
    for k, ((x, y, yaw), z) in enumerate(zip(ORIGINS, HEIGHTS)):
        parts.append(f'<joint name="j{k + 1}" type="revolute"><parent link="{NAMES[k]}"/>'
                     f'<child link="{NAMES[k + 1]}"/><origin xyz="{x} {y} {z}" '
                     f'rpy="0 0 {yaw}"/><axis xyz="0 0 1"/>'
                     '<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>')
    parts.append('</robot>')
    return '\n'.join(parts)


def yaml_chain():
    """Return the same chain as chain.* parameters, the numbers written by hand."""
    return {'chain.link_names': ['kdl_dummy_root'] + NAMES[1:], 'chain.link_lengths': [LAST],
            'chain.joint_origins': [v for origin in ORIGINS for v in origin],
            'chain.joint_names': ['j1', 'j2', 'j3'], 'chain.link_masses': MASSES}


def _configs(**values):
    from_urdf = build_config({'chain.description': 'urdf', 'robot_description': urdf(),
                              **values})
    from_yaml = build_config({**yaml_chain(), **values})
    return from_urdf, from_yaml


@pytest.mark.parametrize('model', ['viscous', 'floating', 'perfect_fluid'])
def test_the_models_answer_the_urdf_and_its_yaml_alike(model):
    extra = {} if model == 'viscous' else {'chain.link_inertias': IZZ}
    from_urdf = build_config({'chain.description': 'urdf', 'robot_description': urdf(),
                              'physics.model': model, 'twist.source': 'connection'})
    from_yaml = build_config({**yaml_chain(), **extra, 'physics.model': model,
                              'twist.source': 'connection'})
    assert from_urdf.chain.link_names == from_yaml.chain.link_names
    rng = np.random.default_rng(3)
    for _ in range(5):
        r, r_dot = rng.uniform(-1.0, 1.0, 3).tolist(), rng.uniform(-1.0, 1.0, 3).tolist()
        a = Pipeline(from_urdf).joint_state(1.0, ['j1', 'j2', 'j3'], r, r_dot)
        b = Pipeline(from_yaml).joint_state(1.0, ['j1', 'j2', 'j3'], r, r_dot)
        assert a.outcome == b.outcome == PUBLISHED
        assert np.allclose(a.beta, b.beta, rtol=0.0, atol=1e-12)
        # The medial frames: <link>_medial with the URDF, <link> from parameters.
        assert np.allclose(a.links.g, b.links.g, rtol=0.0, atol=1e-12)


def test_curvature_and_a_swum_gait_agree():
    from_urdf, from_yaml = _configs()
    r = np.random.default_rng(5).uniform(-1.0, 1.0, (4, 3))
    for a, b in zip(constraint_curvature(from_urdf, r), constraint_curvature(from_yaml, r)):
        assert np.allclose(a, b, rtol=0.0, atol=1e-12)
    gait = ellipse(3, axes=(0.6, 0.4))
    moved = [swim(config, gait, cycles=2).displacements for config in (from_urdf, from_yaml)]
    assert np.allclose(moved[0], moved[1], rtol=0.0, atol=1e-12)
    assert np.abs(moved[0]).max() > 1e-3   # it swims


def test_the_urdf_gives_the_numbers_its_yaml_names():
    from_urdf, from_yaml = _configs()
    d = from_urdf.description.urdf
    assert np.allclose(d.joint_origins, ORIGINS, rtol=0.0, atol=1e-15)
    assert d.link_lengths == pytest.approx([math.hypot(x, y) for x, y, _ in ORIGINS]
                                           + [LAST], abs=1e-15)
    assert np.allclose(d.com_offsets, 0.0, rtol=0.0, atol=1e-15)
    assert d.link_inertias == pytest.approx(IZZ, abs=1e-15)
    assert np.allclose(from_urdf.chain.joint_origins, from_yaml.chain.joint_origins, rtol=0.0,
                       atol=1e-15)

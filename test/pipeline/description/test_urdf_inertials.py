"""
The URDF's inertials in the momentum models: centre-of-mass offsets, leaves, refusals.

References, never the models' own output:

- a rigid body of point masses: its kinetic energy, summed over the points, is
  1/2 xi^T M_i xi (the sign convention of M_i's offset terms);
- pinocchio's CRBA on the URDF itself (its own parser, which merges the fixed
  battery into the tail, and its own recursion): the locked inertia M(r), and
  A = M_xixi^-1 M_xir from it, equal the models';
- along a gait integrated with the reconstruction equation, the links' total
  momentum from finite differences of their centres of mass' world positions
  stays zero, and so the chain's centre of mass stays put;
- the curvature's dA / dr (the gait optimiser's) is central differences of
  pinocchio's A.
"""

from hypothesis import given, strategies as st
import numpy as np
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import inertial
from planar_kinematics.locomotion.connection import physics_of
from planar_kinematics.locomotion.gait import ellipse
from planar_kinematics.locomotion.min_perturbation import cache_key
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import build_config
import pytest

from support import reference_kinematics as ref
from support.com_offset_urdf import com_offset_snake, pinocchio_locked_inertia, URDF
from support.strategies import PROPERTY_SETTINGS

pytest.importorskip('pinocchio')


def test_rigid_body_matrix_is_the_kinetic_energy_of_its_point_masses():
    rng = np.random.default_rng(3)
    masses, points = rng.uniform(0.1, 1.0, 5), rng.normal(size=(5, 2))   # points in g_i
    m = masses.sum()
    c = masses @ points / m
    I_c = np.sum(masses * np.sum((points - c) ** 2, axis=1))
    M = inertial.rigid_body_matrix(m, I_c, c)
    for xi in rng.normal(size=(4, 3)):
        v_x, v_y, omega = xi
        # Each point's velocity in g_i: v + omega x p.
        v = np.stack([v_x - omega * points[:, 1], v_y + omega * points[:, 0]], -1)
        assert 0.5 * xi @ M @ xi == pytest.approx(0.5 * np.sum(masses * np.sum(v * v, -1)),
                                                  rel=1e-13)


@pytest.mark.parametrize('seed', range(4))
def test_locked_inertia_and_connection_are_pinocchios_on_the_urdf(seed):
    config = build_config(URDF)
    assert config.description.joint_signs == (1.0, -1.0)         # joint_2 turns about -z
    assert np.any(config.physics.model.com_offsets != 0.0)
    r = np.random.default_rng(seed).uniform(-2.0, 2.0, 2)
    expected = pinocchio_locked_inertia(URDF['robot_description'], config, r)
    scale = np.abs(expected).max()
    np.testing.assert_allclose(inertial.locked_inertia(config.chain, config.physics.model, r),
                               expected, rtol=0, atol=1e-14 * scale)
    A_pin = np.linalg.solve(expected[:3, :3], expected[:3, 3:])
    connection = config.physics.connection
    A, M_r = connection.metric(r)
    atol = 1e-13 * max(1.0, np.abs(A_pin).max())
    np.testing.assert_allclose(A, A_pin, rtol=0, atol=atol)
    np.testing.assert_allclose(connection.local_connection(r), A_pin, rtol=0, atol=atol)
    np.testing.assert_allclose(connection.local_connection_one(r.tolist()), A_pin, rtol=0,
                               atol=atol)
    np.testing.assert_allclose(inertial.local_connection(config.chain, config.physics.model, r),
                               A_pin, rtol=0, atol=atol)
    M_r_pin = expected[3:, 3:] - expected[3:, :3] @ A_pin
    np.testing.assert_allclose(M_r, M_r_pin, rtol=0, atol=1e-13 * np.abs(M_r_pin).max())
    # The links' own energy at zero momentum is pinocchio's 1/2 q_dot^T M q_dot.
    r_dot = np.array([0.7, -1.2])
    q_dot = np.concatenate([-A_pin @ r_dot, r_dot])
    links = config.chain.body_velocities(r, r_dot, -A_pin @ r_dot).g
    assert inertial.kinetic_energy_of_links(config.chain, config.physics.model, links) == \
        pytest.approx(0.5 * q_dot @ expected @ q_dot, rel=1e-12)
    assert connection.kinetic_energy(r, r_dot) == pytest.approx(0.5 * q_dot @ expected @ q_dot,
                                                                rel=1e-12)


def test_pinocchio_check_fails_without_the_offsets():
    # The same URDF with the offsets dropped from the model: pinocchio disagrees.
    config = build_config(URDF)
    centred = physics_of(config.chain, 'floating',
                         link_inertias=config.physics.model.inertias.tolist())
    r = np.array([0.6, -1.1])
    expected = pinocchio_locked_inertia(URDF['robot_description'], config, r)
    got = inertial.locked_inertia(config.chain, centred, r)
    assert np.abs(got - expected).max() > 1e-2 * np.abs(expected).max()


def test_battery_leaf_counts_in_the_tail():
    with_battery = build_config(URDF).physics.model
    without = build_config(dict(URDF, robot_description=com_offset_snake(battery=False)))
    without = without.physics.model
    assert with_battery.masses[0] == pytest.approx(without.masses[0] + 0.5, abs=1e-15)
    # Its mass, 0.3 m along the 0.4 m tail and 0.05 m to the right, moves the tail's
    # centre of mass: (1.3 (0.13, 0.03) + 0.5 (0.3, -0.05)) / 1.8 - (0.2, 0).
    np.testing.assert_allclose(with_battery.com_offsets[0],
                               [(1.3 * 0.13 + 0.5 * 0.3) / 1.8 - 0.2, (1.3 * 0.03 - 0.025) / 1.8],
                               atol=1e-15)


@given(seed=st.integers(0, 2 ** 32 - 1), N=st.integers(2, 7),
       model=st.sampled_from(['floating', 'perfect_fluid']))
@PROPERTY_SETTINGS
def test_fast_paths_equal_the_readable_model_with_offsets(seed, N, model):
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, 'mobile', base_link=int(rng.integers(N)))
    chain = Chain.from_description(**desc)
    offsets = rng.normal(scale=0.3, size=(N, 2)) * chain.link_lengths[:, None]
    physics = physics_of(chain, model, link_inertias=rng.uniform(0.01, 1.0, N).tolist(),
                         fluid_density=float(rng.uniform(0.1, 5.0)),
                         link_aspect_ratio=rng.uniform(0.05, 1.0, N).tolist(),
                         com_offsets=offsets.tolist())
    connection = physics.connection(chain)
    r = ref.random_joints(rng, desc['joint_types'], size=(3,))
    M = inertial.locked_inertia(chain, physics, r)
    assert np.all(np.linalg.eigvalsh(M) > 0.0)
    A_ref = inertial.local_connection(chain, physics, r)
    M_r_ref = inertial.shape_metric(chain, physics, r)
    A, M_r = connection.metric(r)
    atol = 1e-10 * max(1.0, np.abs(A_ref).max())
    np.testing.assert_allclose(A, A_ref, rtol=0, atol=atol)
    np.testing.assert_allclose(M_r, M_r_ref, rtol=0, atol=1e-10 * max(1e-12, np.abs(M_r).max()))
    for k in range(3):
        np.testing.assert_allclose(connection.local_connection_one(r[k].tolist()), A_ref[k],
                                   rtol=0, atol=atol)


def test_zero_offsets_keep_the_diagonal_path_and_its_numbers():
    rng = np.random.default_rng(8)
    desc = ref.random_chain(rng, 4, 'mobile', base_link=1)
    chain = Chain.from_description(**desc)
    centred = physics_of(chain, 'floating')                        # thin rods
    zeros = physics_of(chain, 'floating', com_offsets=np.zeros((4, 2)).tolist())
    np.testing.assert_array_equal(centred.inertias, chain.link_masses * chain.link_lengths ** 2
                                  / 12)
    assert not centred.connection(chain)._offdiagonal
    # The same min_perturbation cache key as before offsets existed.
    assert len(zeros.cache_items()) == 4 and all(
        np.array_equal(a, b) for a, b in zip(centred.cache_items(), zeros.cache_items()))
    # Offsets change A, so E: chains differing only in them must not share a table.
    keys = {cache_key(chain, physics_of(chain, 'floating', com_offsets=offsets), 'com_mean',
                      1.0, 9)
            for offsets in (np.zeros((4, 2)), [[0.05, 0.0]] * 4, [[0.0, 0.05]] * 4,
                            [[0.0, 0.0]] * 3 + [[0.05, 0.0]])}
    assert len(keys) == 4, 'non-zero com_offsets left the min_perturbation cache key as it was'
    r = ref.random_joints(rng, desc['joint_types'], size=(5,))
    for got, want in zip(zeros.connection(chain).metric(r), centred.connection(chain).metric(r)):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(inertial.rigid_body_matrix(2.0, 0.3),
                                  np.diag([2.0, 2.0, 0.3]))


def _centre_of_mass_momentum(config, result):
    """
    Return the links' total linear and angular momentum (about the origin) at step midpoints.

    Each link's centre of mass in the world is its medial pose composed with its offset;
    velocities are central differences of those positions and of the headings.
    """
    physics = config.physics.model
    poses = result.links                                          # (K + 1, N, 3)
    c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    c_x, c_y = physics.com_offsets.T
    com = np.stack([poses[..., 0] + c * c_x - s * c_y, poses[..., 1] + s * c_x + c * c_y], -1)
    dt = np.diff(result.t)[:, None, None]
    v = np.diff(com, axis=0) / dt                                 # (K, N, 2)
    omega = np.diff(np.unwrap(poses[..., 2], axis=0), axis=0) / dt[..., 0]
    x = 0.5 * (com[1:] + com[:-1])
    m = physics.masses
    linear = np.sum(m[:, None] * v, axis=1)
    angular = np.sum(physics.inertias * omega + m * (x[..., 0] * v[..., 1]
                                                     - x[..., 1] * v[..., 0]), axis=1)
    scale = np.sum(m[:, None] * np.abs(v), axis=(1, 2)).max()
    scale_angular = np.sum(np.abs(physics.inertias * omega), axis=1).max()
    return com, linear, angular, scale, scale_angular


def test_momentum_of_the_urdf_chain_stays_zero_along_a_gait():
    config = build_config(URDF)
    result = swim(config, ellipse(2, (0.9, 0.6), (0.5, 0.3), 0.0, 0.5), cycles=2, steps=4000)
    com, linear, angular, scale, scale_angular = _centre_of_mass_momentum(config, result)
    # Finite differences of a second-order integration: O(dt^2) of the momentum scale.
    assert np.abs(linear).max() < 1e-5 * scale
    assert np.abs(angular).max() < 1e-5 * scale_angular
    m = config.physics.model.masses
    total = np.sum(m[:, None] * com, axis=1) / m.sum()
    assert np.abs(total - total[0]).max() < 1e-6
    # The medial points' mass-weighted mean is not the centre of mass: it moves.
    medial = np.sum(m[:, None] * result.links[..., :2], axis=1) / m.sum()
    assert np.abs(medial - medial[0]).max() > 1e-3
    assert np.all(np.abs(result.displacements[:, 2]) > 1e-3)   # and the chain turns


def test_link_inertias_beside_a_urdf_are_refused_under_a_momentum_model():
    with pytest.raises(ValueError, match=r'^chain\.link_inertias = \[0\.1, 0\.2, 0\.3\]: '
                                         r'chain\.description urdf with physics\.model '
                                         r"floating takes each link's izz from its "
                                         r'<inertial>; leave chain\.link_inertias empty'
                                         r' \(or edit the URDF\)$'):
        build_config(dict(URDF, **{'chain.link_inertias': [0.1, 0.2, 0.3]}))
    # The viscous model has no use for them: ignored, as before.
    build_config(dict(URDF, **{'chain.link_inertias': [0.1, 0.2, 0.3],
                               'physics.model': 'viscous'}))


def test_a_urdf_link_without_inertial_is_massless_under_a_momentum_model():
    # The locked inertia of the others is not singular: A is pinocchio's, whose URDF
    # body is massless too.
    text = com_offset_snake().replace(
        '<inertial><origin xyz="0.2 -0.04 0.0" rpy="0 0 -0.3"/><mass value="0.9"/>'
        '<inertia ixx="0.001" ixy="0.0" ixz="0" iyy="0.006" iyz="0" izz="0.0065"/></inertial>',
        '')
    assert text != com_offset_snake()
    config = build_config(dict(URDF, robot_description=text))
    assert config.chain.link_masses[1] == 0.0 and config.physics.model.inertias[1] == 0.0
    build_config(dict(URDF, robot_description=text, **{'physics.model': 'perfect_fluid'}))
    for seed in range(3):
        r = np.random.default_rng(seed).uniform(-2.0, 2.0, 2)
        M = pinocchio_locked_inertia(text, config, r)
        A_pin = np.linalg.solve(M[:3, :3], M[:3, 3:])
        fast = config.physics.connection
        np.testing.assert_allclose(fast.local_connection_one(r.tolist()), A_pin,
                                   rtol=0, atol=1e-13 * max(1.0, np.abs(A_pin).max()))
        np.testing.assert_allclose(config.physics.connection.local_connection(r), A_pin, rtol=0,
                                   atol=1e-13 * max(1.0, np.abs(A_pin).max()))


def test_only_a_singular_locked_inertia_is_refused_naming_the_links_and_parameters():
    chain = Chain.from_description(['a', 'b', 'c'], [0.3, 0.4, 0.5], ['j1', 'j2'],
                                   link_masses=[0.0, 1.0, 0.0])
    # b a point mass, a and c massless: nothing resists a turn about b's centre.
    with pytest.raises(ValueError, match=r'^physics.model floating: the locked inertia is '
                                         r"singular \(links \['a', 'b', 'c'\] are massless or "
                                         r'point masses.*chain.link_masses.*chain.link_inertias'):
        physics_of(chain, 'floating', link_inertias=[0.0, 0.0, 0.0])
    # Two point masses apart are not singular; nor is one rigid body among massless links.
    physics_of(Chain.from_description(['a', 'b', 'c'], [0.3, 0.4, 0.5], ['j1', 'j2'],
                                      link_masses=[1.0, 0.0, 1.0]),
               'floating', link_inertias=[0.0, 0.0, 0.0])
    physics_of(chain, 'floating', link_inertias=[0.0, 0.1, 0.0])
    physics_of(chain, 'perfect_fluid', link_inertias=[0.0, 0.0, 0.0])   # the fluid's mass


def test_curvature_and_the_gait_optimiser_see_the_offsets():
    # The curvature's A and dA / dr (its own sum of K_i) are pinocchio's A and its
    # central differences.
    config = build_config(URDF)
    text, r, h = URDF['robot_description'], np.array([0.4, -0.9]), 1e-6

    def A_pin(r):
        M = pinocchio_locked_inertia(text, config, r)
        return np.linalg.solve(M[:3, :3], M[:3, 3:])
    A, dA = config.physics.model.connection(config.chain).derivative(r)[:2]
    np.testing.assert_allclose(A, A_pin(r), rtol=0, atol=1e-13)
    for j in range(2):
        step = h * np.eye(2)[j]
        np.testing.assert_allclose(dA[j], (A_pin(r + step) - A_pin(r - step)) / (2 * h),
                                   rtol=0, atol=1e-8)

"""
planar_kinematics_gait and the swim integration for the floating, perfect_fluid and wheeled models.

The floating chain's net rotation per cycle and metric length are checked against
an integration on pinocchio's CRBA (the rotation group of the plane is abelian, so
the base link's rotation over a closed shape loop is the integral of its angular
velocity, -A_theta(r) r_dot, with A from pinocchio's M); the new configs run
from the command line; the wheeled model refuses a gait through a singular shape.
"""

import math
import re

import numpy as np
from planar_kinematics.demo import build_parser
from planar_kinematics.locomotion import inertial, wheeled
from planar_kinematics.locomotion.connection import connection_in_body_frame
from planar_kinematics.locomotion.gait import serpenoid
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.driver_config import gait_from_values
from planar_kinematics.pipeline.config.parameters import config_from_file, load_params_file
import pytest

pin = pytest.importorskip('pinocchio')
from support.pinocchio_inertia import crba, pinocchio_model  # noqa: E402,I100 (pinocchio)
from support.tools import (CONFIG, JOINT_STATE, joint_state, read_bag, run_tool,  # noqa: E402
                           stamp_of, write_bag, xi_of)


def _pinocchio_M(config):
    """Return a function r -> pinocchio's CRBA of the config's chain, in [xi_b; r_dot]."""
    chain = config.chain
    desc = {'link_lengths': chain.link_lengths, 'joint_types': chain.joint_types,
            'link_masses': config.physics.model.masses, 'base_link': chain.base_link}
    model, joints = pinocchio_model(desc, config.physics.model.inertias)
    return lambda r: crba(model, joints, r)


def test_floating_config_turns_by_pinocchios_rotation_per_cycle():
    path = CONFIG / 'floating_three_link.yaml'
    config = config_from_file(path)
    driver = load_params_file(path, 'gait_driver')
    gait = gait_from_values({**driver, 'frequency': 0.5})
    assert gait.offset == (0.8, 0.8)
    result = swim(config, gait, cycles=1, steps=2000)
    # Pinocchio's route: Simpson's rule on omega_b(t) = -(M_xixi^-1 M_xir r_dot)_theta and
    # on sqrt(r_dot^T (M_rr - M_rxi A) r_dot).
    M_of = _pinocchio_M(config)
    t = np.linspace(0.0, 2.0, 2001)
    r, r_dot = gait.joints(t)
    omega, speed = np.empty(len(t)), np.empty(len(t))
    for k in range(len(t)):
        M = M_of(r[k])
        A = np.linalg.solve(M[:3, :3], M[:3, 3:])
        omega[k] = -(A @ r_dot[k])[2]
        speed[k] = math.sqrt(r_dot[k] @ (M[3:, 3:] - M[3:, :3] @ A) @ r_dot[k])
    h = t[1] - t[0]

    def simpson(y):
        return h / 3 * (y[0] + y[-1] + 4 * y[1:-1:2].sum() + 2 * y[2:-1:2].sum())
    rotation = simpson(omega)
    assert abs(rotation) > 0.05
    # The midpoint rule is second order: 2000 steps give ~1e-7 relative.
    assert result.displacements[0, 2] == pytest.approx(rotation, rel=1e-6)
    assert result.cost == pytest.approx(simpson(speed), rel=1e-6)
    assert result.cost_name == 'metric length' and result.power is None


@pytest.mark.parametrize('name, args, words', [
    ('floating_three_link.yaml', ['--offset', '0.8', '0.8'],
     [r'physics\.model floating', r'net rotation per cycle: \+0\.1059\d+ rad',
      r'metric length per cycle: [0-9.]+ kg\^0\.5 m']),
    ('kinematic_snake.yaml', ['--amplitude', '0.5', '--offset', '0.7', '-0.7'],
     [r'physics\.model wheeled', r'cycle 1: x = -0\.59\d+ m',
      r'cost: none \(physics\.model wheeled: the wheels do no work\)']),
    ('ideal_fluid_swimmer.yaml', [],
     [r'physics\.model perfect_fluid', r'cycle 1: x = \+0\.65\d+ m',
      r'metric length per cycle']),
    ('swimmer_viscous.yaml', [],
     [r'drag ratio 2', r'dissipated energy per cycle: [0-9.]+ J', r'mean power: ']),
])
def test_gait_tool_runs_every_model_from_its_config(tmp_path, name, args, words):
    result = run_tool('planar_kinematics_gait', '--params', str(CONFIG / name), '--steps', '400',
                      '--output', str(tmp_path / 'swim.png'), *args)
    assert result.returncode == 0, result.stderr
    for word in words:
        assert re.search(word, result.stdout), (word, result.stdout)
    assert (tmp_path / 'swim.png').stat().st_size > 10_000
    assert 'nan' not in result.stdout and 'inf' not in result.stdout


def test_gait_through_a_singular_snake_shape_is_refused_in_one_line():
    # A serpenoid centred on the straight snake crosses alpha1 = alpha2.
    result = run_tool('planar_kinematics_gait', '--params', str(CONFIG / 'kinematic_snake.yaml'),
                      '--steps', '400')
    assert result.returncode == 1
    assert re.search(r'the gait crosses the singular shapes of physics\.model wheeled between '
                     r'r = \[.*\] and \[.*\] \(det Omega_xi changes sign', result.stderr), \
        result.stderr
    assert result.stderr.count('\n') == 1 and 'Traceback' not in result.stderr


def test_gait_on_a_singular_snake_shape_is_refused():
    config = config_from_file(CONFIG / 'kinematic_snake.yaml')
    # alpha1 = alpha2 at t = 0 exactly: a sample on the singular set itself.
    gait = serpenoid(config.chain.joint_names, 0.5, 0.5, 0.0, (0.2, 0.2))
    with pytest.raises(ValueError, match=r'passes through a singular shape of physics\.model '
                                         r'wheeled: shape r = \[.*condition number inf'):
        swim(config, gait, cycles=1, steps=8)


def test_wheeled_swim_displacement_is_the_sum_of_no_slip_steps():
    # The snake's displacement depends only on the path in shape space: half the steps
    # (same path) gives the same displacement to second order, and so does a slower gait.
    config = config_from_file(CONFIG / 'kinematic_snake.yaml')
    fast = serpenoid(config.chain.joint_names, 0.5, 0.5, math.pi / 2, (0.7, -0.7))
    slow = serpenoid(config.chain.joint_names, 0.5, 0.125, math.pi / 2, (0.7, -0.7))
    a = swim(config, fast, cycles=1, steps=4000).displacements[0]
    b = swim(config, slow, cycles=1, steps=4000).displacements[0]
    np.testing.assert_allclose(a, b, atol=1e-12)
    c = swim(config, fast, cycles=1, steps=2000).displacements[0]
    np.testing.assert_allclose(a, c, atol=1e-5)


def test_serpenoid_offset():
    gait = serpenoid(['a', 'b', 'c'], 0.5, 1.0, 0.3, (0.1, -0.2, 0.4))
    r, r_dot = gait.joints(np.array([0.0, 0.25]))
    np.testing.assert_allclose(r[0], [0.1, -0.2 + 0.5 * math.sin(0.3),
                                      0.4 + 0.5 * math.sin(0.6)])
    np.testing.assert_allclose(r_dot[1], 0.5 * 2 * math.pi * np.cos(
        np.pi / 2 + 0.3 * np.arange(3)))
    assert serpenoid(['a', 'b'], offset=(0.3,)).offset == (0.3, 0.3)
    assert serpenoid(['a', 'b']).offset == ()
    with pytest.raises(ValueError, match=r'offset has 2 values: give one for every joint'):
        serpenoid(['a', 'b', 'c'], offset=(0.1, 0.2))
    with pytest.raises(ValueError, match=r'offset = .*: must be finite'):
        serpenoid(['a', 'b'], offset=(math.inf,))


def test_demo_takes_config_as_params():
    args = build_parser().parse_args(['--config', 'config/kinematic_snake.yaml'])
    assert args.params == 'config/kinematic_snake.yaml'


@pytest.mark.parametrize('name, model', [('floating_three_link.yaml', 'floating'),
                                         ('kinematic_snake.yaml', 'wheeled'),
                                         ('ideal_fluid_swimmer.yaml', 'perfect_fluid')])
def test_new_configs_load_with_their_model(name, model):
    warnings = []
    config = config_from_file(CONFIG / name, warn=warnings.append)
    assert config.physics.name == model and config.physics.connection is not None
    assert config.chain.N == 3 and not warnings


@pytest.mark.parametrize('name', ['floating_three_link.yaml', 'kinematic_snake.yaml',
                                  'ideal_fluid_swimmer.yaml'])
def test_bag_tool_replays_every_model_from_its_config(tmp_path, name):
    # The bag has joint states only (twist.source connection); the straight snake's
    # first sample is singular: skipped, and said so.
    config = config_from_file(CONFIG / name)
    joints = list(config.chain.joint_names)
    shapes = [(0.0, 0.0), (0.6, -0.4), (1.1, -0.2), (0.3, -0.9)]
    rates = [(0.2, 0.1), (0.3, -0.2), (-0.5, 0.4), (0.7, 0.1)]
    records = [('/joint_states', JOINT_STATE, 1.0 + 0.1 * k,
                joint_state(1.0 + 0.1 * k, joints, r, r_dot))
               for k, (r, r_dot) in enumerate(zip(shapes, rates))]
    bag = write_bag(tmp_path / 'in', records)
    result = run_tool('planar_kinematics_bag', '--params', str(CONFIG / name), str(bag),
                      str(tmp_path / 'out'))
    assert result.returncode == 0, result.stderr
    out = read_bag(tmp_path / 'out')
    twists = [(stamp_of(msg), xi_of(msg)) for _, _, msg in out['/body_frame/twist']]
    singular = config.physics.name == 'wheeled'
    assert len(twists) == len(shapes) - singular
    if singular:
        assert 'shape r = [0, 0]' in result.stdout + result.stderr
    module = {'floating': inertial, 'perfect_fluid': inertial, 'wheeled': wheeled}[
        config.physics.name]
    for (stamp, xi), r, r_dot in zip(twists, shapes[singular:], rates[singular:]):
        r, r_dot = np.array(r), np.array(r_dot)
        A = module.local_connection(config.chain, config.physics.model, r)
        A_beta = connection_in_body_frame(config.body_frame.frame, r, A)
        np.testing.assert_allclose(xi, -A_beta @ r_dot, atol=1e-12)

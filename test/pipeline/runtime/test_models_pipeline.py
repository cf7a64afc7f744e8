"""
The floating, perfect_fluid and wheeled models in the shared pipeline: bad input, singular shapes.

Every refusal is one line naming the parameter; a wheeled shape whose constraints do
not fix xi is not published (outcome singular_shape), and nothing non-finite is ever
published, under a fuzz of shapes on and near the singular set.
"""

import math

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.locomotion import wheeled
from planar_kinematics.locomotion.connection import CONDITION_LIMIT, connection_in_body_frame
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import non_finite, Pipeline, PUBLISHED, SINGULAR
import pytest
from support.chains import UNEQUAL_SWIMMER as CHAIN

NAMES = CHAIN['chain.joint_names']
SNAKE = dict(CHAIN, **{'physics.model': 'wheeled', 'physics.wheels': ['tail', 'middle', 'head'],
                       'publish.connection': True, 'odometry.enabled': True,
                       'publish.frames': ['proximal', 'medial', 'distal']})


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


@pytest.mark.parametrize('extra, words', [
    ({'physics.model': 'floating', 'chain.link_inertias': [0.1, -0.2, 0.1]},
     r'chain\.link_inertias\[1\] = -0\.2: must be positive'),
    ({'physics.model': 'floating', 'chain.link_inertias': [0.0, 0.0, 0.0],
      'chain.link_masses': [0.0, 1.0, 0.0]},
     r"^physics.model floating: the locked inertia is singular \(links \['tail', 'middle', "
     r"'head'\] are massless or point masses"),
    ({'physics.model': 'perfect_fluid', 'chain.link_inertias': [0.1, 0.2]},
     r'chain\.link_inertias has 2 values'),
    ({'physics.model': 'perfect_fluid', 'physics.fluid_density': 0.0},
     r'physics\.fluid_density = 0\.0: must be positive'),
    ({'physics.model': 'perfect_fluid', 'physics.fluid_density': -1000.0},
     r'physics\.fluid_density = -1000\.0: must be positive'),
    ({'physics.model': 'perfect_fluid', 'physics.fluid_density': 'water'},
     r'physics\.fluid_density = .water.'),
    ({'physics.model': 'perfect_fluid', 'physics.link_aspect_ratio': 0.0},
     r'physics\.link_aspect_ratio = 0\.0: must be in \(0, 1\]'),
    ({'physics.model': 'perfect_fluid', 'physics.link_aspect_ratio': 1.5},
     r'physics\.link_aspect_ratio = 1\.5: must be in \(0, 1\]'),
    ({'physics.model': 'perfect_fluid', 'physics.link_aspect_ratio': [0.1, 2.0, 0.1]},
     r'physics\.link_aspect_ratio\[1\] = 2\.0: must be in \(0, 1\]'),
    ({'physics.model': 'wheeled', 'physics.wheels': ['tail', 'middle', 'nose']},
     r"physics\.wheels = .*'nose' is not a link of chain\.link_names"),
    ({'physics.model': 'wheeled', 'physics.wheels': ['tail', 'head']},
     r'physics\.wheels = .*under-determined'),
    ({'physics.model': 'wheeled'}, r'physics\.wheels = \[\]: 0 .*under-determined'),
    ({'physics.model': 'wheeled', 'physics.wheels': ['tail', 'head', 'tail']},
     r"physics\.wheels = .*'tail' is named twice"),
    ({'physics.model': 'pendulum'}, r"physics\.model = 'pendulum': must be one of viscous, "
                                    'floating, perfect_fluid, wheeled'),
    ({'physics.model': 'floating', 'publish.power': True},
     r'publish\.power = true: needs physics\.model viscous; physics\.model = floating'),
    ({'physics.model': 'wheeled', 'physics.wheels': ['tail', 'middle', 'head'],
      'publish.kinetic_energy': True},
     r'publish\.kinetic_energy = true: needs physics\.model floating or perfect_fluid; '
     r'physics\.model = wheeled'),
    ({'publish.kinetic_energy': True},
     r'publish\.kinetic_energy = true: .*physics\.model = viscous has no kinetic energy'),
    ({'physics.model': 'wheeled', 'physics.wheels': ['tail', 'middle', 'head'],
      'body_frame.type': 'min_perturbation', 'body_frame.min_perturbation.points': 9},
     r'body_frame\.type = min_perturbation: physics\.model = wheeled is singular on the grid'),
])
def test_bad_model_parameters_are_refused_in_one_line(extra, words):
    with pytest.raises(ValueError, match=words) as error:
        build_config(dict(CHAIN, **extra))
    assert '\n' not in str(error.value)


def test_four_wheels_over_constrain_the_chain():
    params = dict(CHAIN, **{'chain.link_names': ['a', 'b', 'c', 'd'],
                            'chain.link_lengths': [0.5, 0.5, 0.5, 0.5],
                            'chain.joint_names': ['j1', 'j2', 'j3'],
                            'physics.model': 'wheeled', 'physics.wheels': ['a', 'b', 'c', 'd']})
    with pytest.raises(ValueError, match=r'physics\.wheels = .*4 wheeled links .*'
                                         'over-constrained'):
        build_config(params)


def _all_numbers_finite(update):
    return non_finite(update) is None and all(
        math.isfinite(x) for row in update.connection for x in row)


def test_singular_snake_shapes_publish_nothing_and_nothing_non_finite_is_published():
    config = build_config(SNAKE)
    pipeline = Pipeline(config)
    rng = np.random.default_rng(5)
    # Equal-length snake or not, the singular set passes through the straight shape; walk
    # onto it and around it, with steps from 1e-2 down to 1e-15 off it, and far shapes.
    shapes = [[0.0, 0.0], [1e-15, 0.0], [0.0, -1e-12], [1e-9, 1e-9]]
    shapes += [list(x) for x in rng.uniform(-3.0, 3.0, size=(200, 2))]
    shapes += [[x, x * (1 + d)] for x in (0.3, -1.1) for d in (1e-2, 1e-6, 1e-10, 0.0)]
    outcomes = {PUBLISHED: 0, SINGULAR: 0}
    connection = config.physics.connection
    for k, r in enumerate(shapes):
        r_dot = rng.normal(size=2)
        update = pipeline.joint_state(1.0 + 0.01 * k, NAMES, r, r_dot)
        assert update.outcome in outcomes, update.reason
        outcomes[update.outcome] += 1
        _, condition = connection.local_connection_and_condition(np.array(r))
        expected = wheeled.condition_number(
            config.chain,
            wheeled.constraint_matrix(config.chain, config.physics.model, np.array(r))[:, :3])
        if update.outcome == SINGULAR:
            assert 'shape r = [' in update.reason and 'condition number' in update.reason
            assert not expected <= CONDITION_LIMIT * (1 + 1e-6)
        else:
            assert _all_numbers_finite(update)
            assert expected <= CONDITION_LIMIT * (1 + 1e-6)
    assert outcomes[SINGULAR] >= 4 and outcomes[PUBLISHED] >= 150


@pytest.mark.parametrize('model, extra', [
    ('floating', {}),
    ('perfect_fluid', {'physics.fluid_density': 1e3, 'physics.link_aspect_ratio': 1.0}),
])
def test_inertial_models_publish_finite_numbers_at_any_shape(model, extra):
    params = dict(CHAIN, **extra, **{'physics.model': model, 'publish.connection': True,
                                     'publish.kinetic_energy': True, 'odometry.enabled': True})
    pipeline = Pipeline(build_config(params))
    rng = np.random.default_rng(9)
    for k, r in enumerate(rng.uniform(-1e3, 1e3, size=(100, 2))):
        update = pipeline.joint_state(1.0 + 0.01 * k, NAMES, r, rng.normal(size=2) * 1e3)
        assert update.outcome == PUBLISHED, update.reason
        assert _all_numbers_finite(update) and math.isfinite(update.kinetic_energy)
        assert update.kinetic_energy >= 0.0


def test_min_perturbation_frame_on_top_of_the_floating_model():
    # The frame's functionals depend only on A: its rotation row is smaller than the
    # starting frame's over the grid, as for the viscous swimmer.
    params = dict(CHAIN, **{'physics.model': 'floating', 'body_frame.type': 'min_perturbation',
                            'body_frame.min_perturbation.points': 15,
                            'body_frame.min_perturbation.range': 0.8})
    config = build_config(params)
    start = BodyFrame.from_description(config.chain, 'com_mean')
    r = np.random.default_rng(3).uniform(-0.7, 0.7, size=(200, 2))
    A = config.physics.model.connection(config.chain).local_connection(r)
    optimised = connection_in_body_frame(config.body_frame.frame, r, A)
    original = connection_in_body_frame(start, r, A)
    assert np.sum(optimised[:, 2] ** 2) < 0.9 * np.sum(original[:, 2] ** 2)
    # Inertial and viscous tables are cached apart.
    viscous = build_config(dict(params, **{'physics.model': 'viscous'}))
    assert not np.allclose(viscous.body_frame.frame.table.values,
                           config.body_frame.frame.table.values)

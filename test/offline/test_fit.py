"""
planar_kinematics_fit on synthetic motion-capture recordings of the analytic models.

Each recording (:mod:`support.recordings`) follows a random smooth shape path
over the grid's range for 120 s: world poses at 100 Hz with 0.5 mm / 0.1 deg
noise, joint positions at 50 Hz on another clock phase.  The expected A is the
model's own connection (``config.physics.connection`` in the table's frame, as the
node computes it), sampled at the grid points; the fit must lie within 2 % of
the model's largest |A| (RMS over the grid points it estimates).
"""

import math
import subprocess
import sys

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.locomotion.connection import connection_in_body_frame
from planar_kinematics.offline import fit, streams
from planar_kinematics.offline.bags import reading
from planar_kinematics.pipeline.config.parameters import build_config, config_from_file
from planar_kinematics.pipeline.config.params_file import load_params_file
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest
from support.recordings import (model_connection, model_table, ODOMETRY, POSE_COVARIANCE,
                                POSE_STAMPED, recording, shape_path, TF_MESSAGE)
from support.tools import (assert_clean_error, CONFIG, joint_state, REPO, ros_env, write_bag)

MODELS = {'viscous': 'swimmer_viscous.yaml', 'floating': 'floating_three_link.yaml',
          'perfect_fluid': 'ideal_fluid_swimmer.yaml', 'wheeled': 'kinematic_snake.yaml'}
# The path's box: the grid (+-1 rad) less a margin; the wheeled snake's stays in the
# quadrant alpha1 > 0 > alpha2, away from its singular shapes alpha1 = alpha2.
BOXES = {'wheeled': ((0.2, -0.97), (0.97, -0.2))}
RANGE, POINTS, DURATION = 1.0, 7, 120.0
# Measured on these recordings (docs/offline.md): RMS error / max |A| per model.
TOLERANCE = 0.02


def run_fit(*args, timeout=300):
    """Run planar_kinematics_fit from this checkout; return the CompletedProcess."""
    return subprocess.run([sys.executable, '-m', 'planar_kinematics.offline.fit_tool',
                           *map(str, args)], env=ros_env(), stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=timeout, cwd=REPO)


def fitted(params, bags, **options):
    """Return the library's Fit of ``bags`` (one process, bag order)."""
    config = config_from_file(params)
    options = fit.Options(**{'pose_topic': '/mocap/pose', 'extent': RANGE, 'points': POINTS,
                             **options})
    results = [fit.reduce_bag(params, bag, options) for bag in bags]
    for result in results:
        assert result.error is None, result.error
    return fit.combine(results, config, options), config


def relative_error(table, truth):
    """Return the RMS of (fit - truth) over the estimated points, over the largest |truth|."""
    covered = table.estimated
    error = (table.A - truth)[:, :, covered]
    return float(np.sqrt(np.mean(error ** 2)) / np.abs(truth[:, :, covered]).max())


def box(model):
    low, high = BOXES.get(model, (-0.97, 0.97))
    return np.array(low, dtype=float), np.array(high, dtype=float)


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


def node_on_table(params, path, config, model, seed=11, duration=30.0):
    """
    Return (xi the node's pipeline publishes, the model's xi) along a new 50 Hz path.

    The params file with ``physics.model: table`` on the fitted file; the path keeps
    inside the recorded box, shrunk by 10 % about its centre (wheeled: inside the grid
    cells whose corners are all estimated, alpha1 >= 1/3 >= -alpha2).
    """
    pipeline = Pipeline(table_config(params, path))
    low, high = ((0.36, -0.95), (0.95, -0.36)) if model == 'wheeled' else box(model)
    low, high = np.array(low), np.array(high)
    centre, half = 0.5 * (low + high), 0.45 * (high - low)
    r, r_dot = shape_path(config.chain.n, duration, centre - half, centre + half, seed)
    t = np.arange(0.0, duration, 0.02)
    names = list(config.chain.joint_names)
    published = []
    for k, tk in enumerate(t):
        update = pipeline.joint_state(1.0 + tk, names, r(tk).tolist(), r_dot(tk).tolist())
        assert update.outcome == PUBLISHED, update.reason
        published.append(update.beta)
    truth = -np.einsum('kij,kj->ki', model_connection(config)(r(t)), r_dot(t))
    return np.array(published), truth


@pytest.mark.parametrize('model', sorted(MODELS))
def test_fit_is_within_2_percent_of_each_analytic_model(tmp_path, model):
    params = CONFIG / MODELS[model]
    config = config_from_file(params)
    bag = recording(tmp_path / 'bag', config, DURATION, *box(model), seed=3)
    result, config = fitted(params, [bag])
    table = result.table
    # The node on the fitted table predicts xi within 5 % (RMS error over RMS xi).
    path = tmp_path / 'table.npz'
    fit.save(path, result, config, fit.Options(extent=RANGE, points=POINTS))
    xi, truth = node_on_table(params, path, config, model)
    assert np.sqrt(np.mean((xi - truth) ** 2)) / np.sqrt(np.mean(truth ** 2)) < 0.05
    assert table.frame == 'com_mean'
    assert relative_error(table, model_table(config, table.axes)) < TOLERANCE
    # The box covers the grid but for its corners' neighbours (wheeled: a quadrant).
    assert table.estimated.sum() >= (9 if model == 'wheeled' else 45)
    assert np.all(np.isfinite(table.A)) and np.all(np.isfinite(table.residual))
    assert np.all(table.samples[~table.estimated] == 0)
    assert np.all(table.samples[table.estimated] > 0)
    assert result.heldout.samples > 0.15 * result.samples


def test_pose_of_a_link_frame_on_tf_and_a_table_in_another_frame(tmp_path):
    # The mocap body is link1's distal frame, sent as TF; the table asked in centered.
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    frame = BodyFrame.from_description(config.chain, 'link', link='link1', point='distal')
    bag = recording(tmp_path / 'bag', config, DURATION, *box('viscous'), seed=5, frame=frame,
                    pose_topic='/tf', tf_child='swimmer_tail')
    result, config = fitted(params, [bag], pose_topic='/tf', pose_frame='link1_distal',
                            frame='centered')
    centered = BodyFrame.from_description(config.chain, 'centered')
    grid = np.stack(np.meshgrid(*result.table.axes, indexing='ij'), axis=-1)
    A = config.physics.connection.local_connection(grid)
    truth = connection_in_body_frame(centered, grid, A)
    truth = np.moveaxis(np.moveaxis(truth, -2, 0), -1, 1)
    assert result.table.frame == 'centered'
    assert relative_error(result.table, truth) < TOLERANCE


def test_every_pose_type_gives_the_same_samples(tmp_path):
    # PoseStamped, Odometry, PoseWithCovarianceStamped and TF of one motion: one stream.
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    samples = {}
    for kind in (POSE_STAMPED, ODOMETRY, POSE_COVARIANCE, TF_MESSAGE):
        bag = recording(tmp_path / kind.replace('/', '_'), config, 10.0, -0.97, 0.97, seed=2,
                        pose_type=kind if kind != TF_MESSAGE else POSE_STAMPED,
                        tf_child='mocap_body' if kind == TF_MESSAGE else None)
        samples[kind] = fit.bag_samples(bag, config, fit.Options(pose_topic='/mocap/pose'))
    for kind, got in samples.items():
        for name, expected in zip(got._fields, samples[POSE_STAMPED]):
            np.testing.assert_array_equal(getattr(got, name), expected, err_msg=kind)
    assert len(samples[ODOMETRY].t) > 400


def test_tf_with_several_children_needs_the_child_named(tmp_path):
    from support.recordings import tf_message
    records = [('/tf', TF_MESSAGE, 1.0 + 0.01 * k, tf_message(1.0 + 0.01 * k, (0.0, 0.0, 0.0),
                                                              child))
               for k in range(10) for child in ('a', 'b')]
    records += [('/joint_states', 'sensor_msgs/msg/JointState', 1.0 + 0.02 * k,
                 joint_state(1.0 + 0.02 * k, ['alpha1', 'alpha2'], [0.0, 0.0]))
                for k in range(5)]
    bag = write_bag(tmp_path / 'bag', sorted(records, key=lambda record: record[2]))
    out = tmp_path / 't.npz'
    common = ('--params', CONFIG / MODELS['viscous'], bag, '--pose-topic', '/tf', '--range', 1,
              '--points', 5, '--out', out)
    assert_clean_error(run_fit(*common), "transforms to several frames ['a', 'b']")
    assert_clean_error(run_fit(*common, '--tf-child', 'c'), "no transform to 'c'")
    assert not out.exists()


def test_measured_body_twists(tmp_path):
    params = CONFIG / MODELS['perfect_fluid']
    config = config_from_file(params)
    bag = recording(tmp_path / 'bag', config, DURATION, *box('perfect_fluid'), seed=6,
                    twist_topic='/body_twist')
    result, config = fitted(params, [bag], pose_topic=None, twist_topic='/body_twist')
    assert relative_error(result.table, model_table(config, result.table.axes)) < TOLERANCE


def test_glitches_and_gaps_do_not_spoil_the_fit(tmp_path):
    # Ten marker swaps (5 cm, 5 deg) and two gaps of both streams; the heading starts at
    # 3.1 rad and crosses +-pi (mocap sends it wrapped).
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    rng = np.random.default_rng(9)
    bag = recording(tmp_path / 'bag', config, DURATION, *box('viscous'), seed=3,
                    glitches=rng.choice(12000, 10, replace=False),
                    drop=lambda t: 30.0 < t < 32.5 or 70.0 < t < 71.0,
                    origin=(1.0, -2.0, 3.1))
    result, config = fitted(params, [bag])
    truth = model_table(config, result.table.axes)
    assert relative_error(result.table, truth) < TOLERANCE
    with reading(bag) as reader:
        heading = streams.read_poses(reader, '/mocap/pose').values[:, 2]
    assert heading.max() > math.pi and np.abs(np.diff(heading)).max() < 0.2   # unwrapped
    # No sample from inside a gap, or from a window across one.
    t = fit.bag_samples(bag, config, fit.Options(pose_topic='/mocap/pose')).t - 50.0
    assert not np.any((t > 30.0 - 0.2) & (t < 32.5 + 0.2))


def table_config(params, path):
    """Return the Config of ``params`` with ``physics.model: table`` on the file ``path``."""
    values = {name: value for name, value in load_params_file(params).items()
              if not name.startswith('physics.') and name not in (
                  'publish.power', 'publish.kinetic_energy')}
    values.update({'physics.model': 'table', 'physics.connection_table': str(path)})
    return build_config(values)


def test_a_table_round_trips_through_a_recording(tmp_path):
    # A table (the viscous model on the grid) drives the swimmer through the node's own
    # physics.model table (its multilinear interpolant); noise-free poses are recorded; the
    # fit gives the table back.
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    axes = (np.linspace(-RANGE, RANGE, POINTS),) * 2
    table = model_table(config, axes)
    path = tmp_path / 'table.npz'
    np.savez(path, r1=axes[0], r2=axes[1], A=table, frame=np.array('com_mean'))
    node = table_config(params, path)
    bag = recording(tmp_path / 'bag', node, DURATION, -RANGE, RANGE, seed=4,
                    pose_noise=(0.0, 0.0))
    result, _ = fitted(params, [bag])
    assert result.table.estimated.all()
    assert relative_error(result.table, table) < 0.01


def test_the_tool_writes_the_table_format(tmp_path):
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    bags = [recording(tmp_path / f'run{k}', config, 40.0, *box('viscous'), seed=20 + k)
            for k in range(2)]
    out = tmp_path / 'table.npz'
    result = run_fit('--params', params, *bags, '--pose-topic', '/mocap/pose', '--range', 1,
                     '--points', 5, '--out', out)
    assert result.returncode == 0, result.stderr
    assert 'Traceback' not in result.stderr
    assert 'held out' in result.stdout and f'wrote {out}' in result.stdout
    with np.load(out) as table:
        assert table['A'].shape == (3, 2, 5, 5)
        for key in ('r1', 'r2'):
            assert np.array_equal(table[key], np.linspace(-1.0, 1.0, 5))
        assert str(table['frame']) == 'com_mean'
        assert table['samples'].shape == (5, 5) and table['samples'].dtype.kind == 'i'
        assert table['residual'].shape == (3, 2, 5, 5)
        assert np.all(np.isfinite(table['A'])) and np.all(np.isfinite(table['residual']))
        assert list(table['joint_names']) == ['alpha1', 'alpha2']
        assert table['heldout_rms_error'].shape == (3,)
    assert not list(tmp_path.glob('.table.npz.partial-*'))


def test_node_rates_give_the_causal_estimate(tmp_path):
    # --rates node: the node's own causal estimator, through its input tracker (1.19 % with
    # the backward difference, 1.08 % with the adaptive Kalman filter; smoothed: 1.00 %).
    params = CONFIG / MODELS['viscous']
    config = config_from_file(params)
    bag = recording(tmp_path / 'bag', config, DURATION, *box('viscous'), seed=3)
    result, config = fitted(params, [bag], rates='node')
    error = relative_error(result.table, model_table(config, result.table.axes))
    assert error < TOLERANCE


# -- bad input: one line, exit 1, nothing written --------------------------------------

def pose_only_bag(path, times):
    """Write a bag of poses only, at ``times``."""
    from support.recordings import pose_message, POSE_STAMPED
    return write_bag(path, [('/mocap/pose', POSE_STAMPED, t, pose_message(t, (t, 0.0, 0.0)))
                            for t in times])


def joints_and_poses(path, joint_times, pose_times, nan=None):
    """Write a bag of joint states and poses at the given times (``nan``: which are NaN)."""
    from support.recordings import pose_message, POSE_STAMPED
    x = math.nan if nan == 'poses' else 0.1
    alpha1 = math.nan if nan == 'joints' else 0.1
    records = [('/mocap/pose', POSE_STAMPED, t, pose_message(t, (x * t, 0.0, 0.0)))
               for t in pose_times]
    records += [('/joint_states', 'sensor_msgs/msg/JointState', t,
                 joint_state(t, ['alpha1', 'alpha2'], [alpha1 * math.sin(t), 0.2]))
                for t in joint_times]
    return write_bag(path, sorted(records, key=lambda record: record[2]))


@pytest.mark.parametrize('case', ['no_joint_states', 'no_pose_topic', 'no_overlap',
                                  'nan_poses', 'nan_joints'])
def test_bad_bags_are_one_line_and_exit_1(tmp_path, case):
    params = CONFIG / MODELS['viscous']
    if case.startswith('nan_'):
        # Every sample dropped as not finite: the empty streams were an IndexError.
        what = case[len('nan_'):]
        bag = joints_and_poses(tmp_path / 'bag', np.arange(0.0, 5.0, 0.02),
                               np.arange(0.0, 5.0, 0.01), nan=what)
        words = (f'no message on {"/mocap/pose" if what == "poses" else "/joint_states"} has '
                 'finite values',)
    elif case == 'no_joint_states':
        bag = pose_only_bag(tmp_path / 'bag', np.arange(0.0, 5.0, 0.01))
        words = ('no topic /joint_states',)
    elif case == 'no_pose_topic':
        bag = joints_and_poses(tmp_path / 'bag', np.arange(0.0, 5.0, 0.02), [])
        words = ('no topic /mocap/pose',)
    else:
        bag = joints_and_poses(tmp_path / 'bag', np.arange(0.0, 5.0, 0.02),
                               np.arange(10.0, 15.0, 0.01))
        words = ('do not overlap',)
    out = tmp_path / 'table.npz'
    result = run_fit('--params', params, bag, '--pose-topic', '/mocap/pose', '--range', 1,
                     '--points', 5, '--out', out)
    assert_clean_error(result, str(bag), *words)
    assert not out.exists()


def test_bad_options_are_one_line(tmp_path):
    bag = pose_only_bag(tmp_path / 'bag', [0.0])
    for args, words in ((('--pose-frame', 'tail'), ("--pose-frame 'tail': no chain frame",)),
                        (('--frame', 'link'), ("--frame 'link': the table frame",)),
                        (('--range', '-1'), ('--range -1: must be a positive',)),
                        (('--points', '2'), ('--points 2: at least 3',)),
                        (('--points', '2000'), ('--points 2000: a 2000^2 grid needs',))):
        argv = ['--params', CONFIG / MODELS['viscous'], bag, '--pose-topic', '/p', '--range',
                '1', '--points', '5', '--out', tmp_path / 't.npz', *args]
        assert_clean_error(run_fit(*argv), *words)


def test_setup_names_the_entry_point():
    setup = (REPO / 'setup.py').read_text(encoding='utf-8')
    assert "'planar_kinematics_fit = planar_kinematics.offline.fit_tool:main'" in setup
    assert model_connection   # the recordings' model is the config's own

"""
planar_kinematics_plot and the shared plotting code.

The tool runs as a subprocess on bags written here; a PNG is checked by its
signature and size (a plot with configurations is taller than one of twists
only).  The snapshot geometry is checked by a property of the body frame
itself: in a com_mean beta, the mass-weighted mean of the medial positions and
of the link angles is zero.
"""

from matplotlib.figure import Figure
import numpy as np
from planar_kinematics.offline import plot_tool
from planar_kinematics.offline.plotting import (chain_frames_for_plot, plotted_topics,
                                                snapshot_indices)
from planar_kinematics.pipeline.config.parameters import config_from_file
import pytest
from support.model import Model
from support.tools import (assert_clean_error, CONFIG, input_records, JOINT_STATE, joint_state,
                           png_size, run_tool, smooth_inputs, TWIST_STAMPED, twist_stamped,
                           write_bag)

SWIMMER = CONFIG / 'three_link_swimmer.yaml'
TOOL = 'planar_kinematics_plot'


@pytest.fixture
def swimmer_input(tmp_path):
    """Return an input bag of the swimmer: 100 joint states and twists at 50 Hz."""
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 100)
    return write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi))


def test_input_bag_gives_configurations_and_twists(tmp_path, swimmer_input):
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', swimmer_input, '--output',
                      tmp_path / 'in.png', '--period', '1.0')
    assert result.returncode == 0, result.stderr
    assert 'configurations and 10 computed twist topics' in result.stdout
    width, height = png_size(tmp_path / 'in.png')
    assert width == 1000 and height > 700
    assert (tmp_path / 'in.png').stat().st_size > 30_000


def test_output_bag_gives_twists_only(tmp_path, swimmer_input):
    assert run_tool('planar_kinematics_bag', '--params', SWIMMER, swimmer_input,
                    tmp_path / 'out').returncode == 0
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', tmp_path / 'out', '--output',
                      tmp_path / 'out.png')
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith('planar_kinematics_plot: 10 recorded twist topics')
    run_tool(TOOL, '--params', SWIMMER, '--bag', swimmer_input, '--output',
             tmp_path / 'in.png')
    width, height = png_size(tmp_path / 'out.png')
    assert width == 1000
    assert height < png_size(tmp_path / 'in.png')[1]   # no configuration row


def test_fixed_chain_and_options(tmp_path):
    params = CONFIG / 'rp_arm.yaml'
    model = Model.from_file(params)
    times, r, r_dot, _ = smooth_inputs(2, 60, seed=9)
    bag = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot), 'sqlite3')
    result = run_tool(TOOL, '--params', params, '--bag', bag, '--output', tmp_path / 'rp.png',
                      '--snapshots', '3', '--span', '0.5', '--title', 'RP arm')
    assert result.returncode == 0, result.stderr
    assert png_size(tmp_path / 'rp.png')[0] == 1000


def test_bag_without_usable_topics(tmp_path):
    bag = write_bag(tmp_path / 'in', [('/other', TWIST_STAMPED, 1.0,
                                       twist_stamped(1.0, (0.0, 0.0, 0.0)))])
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', bag, '--output', tmp_path / 'x.png')
    assert_clean_error(result, 'neither /joint_states nor any twist topic',
                       'topics in the bag: /other')
    assert not (tmp_path / 'x.png').exists()


def test_errors_are_one_line(tmp_path, swimmer_input):
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', tmp_path / 'nope', '--output',
                      tmp_path / 'x.png')
    assert_clean_error(result, 'no such bag')
    result = run_tool(TOOL, '--params', tmp_path / 'none.yaml', '--bag', swimmer_input,
                      '--output', tmp_path / 'x.png')
    assert_clean_error(result, 'cannot read params file')
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', swimmer_input, '--output',
                      tmp_path / 'x.jpg')
    assert result.returncode == 2 and 'must end in .png' in result.stderr


def test_joint_states_the_node_refuses_are_not_drawn(tmp_path):
    # A NaN position (a driver's missing encoder) is refused by the node; the plot drew
    # it, and a NaN snapshot made matplotlib refuse the figure size (a traceback).
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 100)
    r = np.array(r, dtype=float)
    r[::3, 0] = np.nan
    bag = write_bag(tmp_path / 'some', input_records(model, times, r, r_dot, xi))
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', bag, '--output', tmp_path / 's.png',
                      '--period', '1.0')
    assert result.returncode == 0, result.stderr
    assert png_size(tmp_path / 's.png')[0] == 1000
    r[:, 0] = np.nan
    bag = write_bag(tmp_path / 'all', input_records(model, times, r, r_dot, xi))
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', bag, '--output', tmp_path / 'a.png')
    assert_clean_error(result, 'nothing to plot')
    assert not (tmp_path / 'a.png').exists()


def test_snapshot_frames_are_centred_on_a_com_mean_beta():
    config = config_from_file(SWIMMER)
    _, r, _, _ = smooth_inputs(2, 7, seed=11)
    f, h, reference = chain_frames_for_plot(config, r)
    w = config.chain.link_masses / config.chain.link_masses.sum()
    medial = 0.5 * (f[..., :2] + h[..., :2])                      # (k, N, 2)
    np.testing.assert_allclose(np.einsum('kni,n->ki', medial, w), 0.0, atol=1e-12)
    np.testing.assert_allclose(f[..., 2] @ w, 0.0, atol=1e-12)
    np.testing.assert_allclose(reference, 0.0)
    # Each link drawn with its own length.
    np.testing.assert_allclose(np.hypot(*np.moveaxis(h[..., :2] - f[..., :2], -1, 0)),
                               np.broadcast_to(config.chain.link_lengths, f.shape[:2]))


def test_snapshot_indices_cover_one_period():
    t = np.arange(0.0, 4.0, 0.02)
    indices = snapshot_indices(t, 4, period=2.0)
    np.testing.assert_allclose(t[indices], [0.0, 0.5, 1.0, 1.5], atol=0.011)
    assert snapshot_indices(t, 3)[-1] == len(t) - 1


def test_plotted_topics_prefer_medial_frames():
    config = config_from_file(SWIMMER)
    names = [t.topic for t in plotted_topics(config)]
    assert names == ['/link_twists/link1', '/link_twists/link2', '/link_twists/link3',
                     '/body_frame/twist']


def test_params_file_that_does_not_match_the_bag(tmp_path):
    times = [1.0, 1.02, 1.04]
    source = write_bag(tmp_path / 'in', [
        ('/joint_states', JOINT_STATE, t, joint_state(t, ['a', 'b'], [0.1, 0.2], [0.0, 0.0]))
        for t in times])
    result = run_tool(TOOL, '--params', SWIMMER, '--bag', source, '--output',
                      tmp_path / 'x.png')
    assert_clean_error(result, 'the params file does not match the bag',
                       "the chain's joints: ['alpha1', 'alpha2']", "the bag's: ['a', 'b']")
    assert not (tmp_path / 'x.png').exists()


def test_each_axis_draws_its_own_component(tmp_path, monkeypatch):
    # Recorded twists whose three components and topics all differ: each axis,
    # found by its label, must draw that component of each topic, at its times.
    config = config_from_file(SWIMMER)
    times = 100.0 + np.arange(20) / 50.0
    records, sent = [], {}
    for number, topic in enumerate(plotted_topics(config)):
        ramp = np.arange(20)
        values = np.stack([1.0 + number + 0.01 * ramp, -5.0 - number - 0.02 * ramp,
                           20.0 + number + 0.03 * ramp], axis=-1)
        sent[topic.frame_id] = values
        records += [(topic.topic, TWIST_STAMPED, t, twist_stamped(t, xi, topic.frame_id))
                    for t, xi in zip(times, values)]
    source = write_bag(tmp_path / 'twists', records)
    figures = []
    monkeypatch.setattr(Figure, 'savefig', lambda self, *a, **k: figures.append(self))
    assert plot_tool.main(['--params', str(SWIMMER), '--bag', str(source), '--output',
                           str(tmp_path / 'p.png')]) == 0
    (figure,) = figures
    axes = {ax.get_ylabel(): ax for ax in figure.axes if ax.get_ylabel()}
    for component, label in enumerate(['v_x [m/s]', 'v_y [m/s]', '\u03c9 [rad/s]']):
        lines = {line.get_label(): line for line in axes[label].get_lines()
                 if not line.get_label().startswith('_')}
        assert len(lines) == len(sent)
        for frame_id, values in sent.items():
            line = lines.get(frame_id) or lines[f'\u03b2 ({frame_id})']
            np.testing.assert_allclose(line.get_xdata(), times - times[0], atol=1e-9)
            np.testing.assert_array_equal(line.get_ydata(), values[:, component])

"""
The demo's live table and the run plot say what they show.

The table names the frames, the components and their units, and every row
the time of the sample it prints; the plot names the chain in its title, has
a length scale and marks the head and tail of every snapshot.  Pure: a fake
recorder feeds the table, and the figure is taken before it is saved.
"""

import os

from matplotlib.figure import Figure
import numpy as np
from planar_kinematics.demo import LiveTable
from planar_kinematics.offline import bags
from planar_kinematics.offline.plotting import plot_run, scale_bar_length
from planar_kinematics.pipeline.config.parameters import config_from_file
import pytest
from support.tools import CONFIG

SWIMMER = os.path.join(CONFIG, 'three_link_swimmer.yaml')


class FakeClock:
    """A clock that is always at 1.5 s after the first joint state."""

    def now(self):
        class Now:
            nanoseconds = 11_500_000_000
        return Now()


class FakeRecorder:
    """Latest samples per topic, as :class:`planar_kinematics.demo.Recorder` gives them."""

    def __init__(self, samples):
        self.samples = samples
        self.counts = dict.fromkeys(samples, 1)
        self.latest = dict.fromkeys(samples, b'')
        self.first_joint_state = 10_000_000_000

    def sample(self, topic):
        return self.samples.get(topic)

    def twist(self, topic):
        sample = self.samples.get(topic)
        return None if sample is None else sample[1]

    def get_clock(self):
        return FakeClock()


@pytest.fixture
def swimmer():
    return config_from_file(SWIMMER)


def test_table_header_names_frames_components_and_units(swimmer):
    samples = {t.topic: (1.25 if t.link != 2 else 0.75, (0.1, -0.2, 0.3))
               for t in bags.output_topics(swimmer)}
    samples[bags.BETA_TOPIC] = (1.5, (0.4, 0.5, -0.6))
    lines = LiveTable(swimmer, FakeRecorder(samples), 4.0, 2.0).table()
    text = '\n'.join(lines[:4])
    for words in ('v_x [m/s]', 'v_y [m/s]', '\u03c9 [rad/s]', 'proximal frames',
                  'medial frames', 'distal frames', 'body velocities'):
        assert words in text, text
    rows = {line.split()[0]: line for line in lines[4:]}
    # Each row ends (beta: before its description) with its own sample's time.
    assert rows['link1'].split()[-1] == '1.25'
    assert rows['link3'].split()[-1] == '0.75'
    assert '1.50' in rows['beta'].split('(')[0].split()[-1]
    assert rows['link1'].split()[1:4] == ['+0.100', '-0.200', '+0.300']


def test_plain_lines_have_a_header_and_the_sample_time(swimmer):
    samples = {t.topic: (2.0, (0.1, -0.2, 0.3)) for t in bags.output_topics(swimmer)}
    samples[bags.BETA_TOPIC] = (2.0, (0.4, 0.5, -0.6))
    table = LiveTable(swimmer, FakeRecorder(samples), 4.0, 2.0)
    header = table.header()
    for words in ('medial frames', 'v_x [m/s]', 'v_y [m/s]', '\u03c9 [rad/s]'):
        assert words in header, header
    assert 'sample at 2.00 s' in table.line()


@pytest.mark.parametrize('scale, expected', [(1.0, 1.0), (0.75, 0.5), (0.3, 0.2),
                                             (2.4, 2.0), (0.05, 0.05), (12.0, 10.0)])
def test_scale_bar_is_a_round_length_not_longer_than_a_link(scale, expected):
    assert scale_bar_length(scale) == pytest.approx(expected)


def _figure_of(monkeypatch, tmp_path, config, **kwargs):
    """Run plot_run on a synthetic run of ``config``; return the Figure it saved."""
    saved = []
    monkeypatch.setattr(Figure, 'savefig', lambda self, *a, **k: saved.append(self))
    t = np.linspace(0.0, 2.0, 41)
    r = np.stack([0.6 * np.sin(np.pi * t), 0.6 * np.sin(np.pi * t + 1.0)], axis=1)
    twists = {topic.topic: bags.Series(t, np.tile([0.1, 0.0, 0.2], (len(t), 1)))
              for topic in bags.output_topics(config)}
    plot_run(tmp_path / 'x.png', config, bags.Run(bags.Series(t, r), twists, 'recorded'),
             period=2.0, snapshots=4, **kwargs)
    (figure,) = saved
    return figure


def test_plot_title_names_the_chain_and_the_given_title(monkeypatch, tmp_path, swimmer):
    figure = _figure_of(monkeypatch, tmp_path, swimmer)
    title = figure._suptitle.get_text()
    assert '3-link mobile chain' in title and 'link1, link2, link3' in title, title
    figure = _figure_of(monkeypatch, tmp_path, swimmer, title='run.bag (three_link_swimmer.yaml)')
    title = figure._suptitle.get_text()
    assert 'three_link_swimmer.yaml' in title and '3-link mobile chain' in title, title


def test_snapshots_have_a_length_scale_and_head_and_tail_marks(monkeypatch, tmp_path,
                                                               swimmer):
    figure = _figure_of(monkeypatch, tmp_path, swimmer)
    snapshots = figure.axes[0]
    texts = [text.get_text() for text in snapshots.texts]
    assert 'head' in texts and 'tail' in texts, texts
    assert '1 m' in texts, texts   # unit links: a 1 m bar
    bars = [line for line in snapshots.lines if len(line.get_xdata()) == 2
            and line.get_ydata()[0] == line.get_ydata()[1]
            and abs(np.ptp(line.get_xdata()) - 1.0) < 1e-12 and line.get_color() == 'black']
    assert bars, 'no 1 m scale bar'
    heads = [line for line in snapshots.lines if line.get_marker() == 'o'
             and line.get_markerfacecolor() not in ('white', 'w', (1.0, 1.0, 1.0, 1.0))
             and len(line.get_xdata()) == 1]
    tails = [line for line in snapshots.lines if line.get_marker() == 's']
    assert len(heads) == len(tails) == 4

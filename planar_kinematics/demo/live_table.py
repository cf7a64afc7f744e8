"""The demo's live table: the body velocities being published, redrawn in place or as lines."""

import os
import sys
import time

from planar_kinematics.core.chain import POINTS
from planar_kinematics.offline import bags
from planar_kinematics.offline.plotting import COMPONENTS, plotted_topics

PLAIN_PERIOD = 0.5       # s between two lines when stdout is not a terminal
TTY_PERIOD = 0.1         # s between two redraws of the table on a terminal


def _number(value):
    return '      -' if value is None else f'{value:+7.3f}'


def _time(sample):
    return '      -' if sample is None else f'{sample[0]:7.2f}'


OMEGA = '\u03c9'
UNITS = '(' + ', '.join(label for _, label in COMPONENTS) + ')'


class LiveTable:
    """The body velocities being published: a table redrawn in place, or plain lines."""

    def __init__(self, config, recorder, duration, period, stream=sys.stdout):
        self.config = config
        self.recorder = recorder
        self.duration = duration
        self.period = period
        self.stream = stream
        self.tty = stream.isatty() and os.environ.get('TERM', '') != 'dumb'
        self.interval = TTY_PERIOD if self.tty else PLAIN_PERIOD
        self._next = 0.0
        self._drawn = 0
        self._last_line = None
        self.topics = bags.output_topics(config)
        self.twist_topics = [t.topic for t in self.topics]

    def _status(self):
        recorder = self.recorder
        received = sum(recorder.counts.get(t, 0) for t in self.twist_topics)
        if recorder.first_joint_state is None:
            return f'waiting for the gait... twists received: {received}'
        t = (recorder.get_clock().now().nanoseconds - recorder.first_joint_state) * 1e-9
        t = min(t, self.duration)
        return (f't = {t:5.2f} s of {self.duration:.2f} s (cycle {t / self.period:4.2f} of '
                f'{self.duration / self.period:g})   twists received: {received}')

    def _kind(self):
        """Return what the numbers are: body velocities, or the representation chosen."""
        representation = self.config.representation
        return ('body velocities' if representation == 'body'
                else f'{representation} velocities')

    def table(self):
        """
        Return the lines of the table: one row per link, one column group per point.

        A header names the frames and the components with their units; each row
        ends with the time of the samples it shows (header stamp, s after the
        first joint state).
        """
        points = list(self.config.publish_frames)
        by_key = {(t.point, t.link): t.topic for t in self.topics}
        cells = ' '.join(f'{"v_x":>7} {"v_y":>7} {OMEGA:>7}' for _ in points)
        names = [f'{p + " frames":^23}' for p in points]
        width = max(len(n) for n in self.config.chain.link_names + ('beta',)) + 2
        lines = [self._status(),
                 f'{self._kind()} of the {", ".join(points)} frames and of beta, '
                 f"{UNITS}; t: the stamp of each row's samples",
                 ' ' * width + ' '.join(names),
                 f'{"link":<{width}}' + cells + f' {"t [s]":>7}']
        for i, name in enumerate(self.config.chain.link_names):
            row, first = [], None
            for point in points:
                sample = self.recorder.sample(by_key[(POINTS.index(point), i)])
                first = first or sample
                xi = None if sample is None else sample[1]
                row.append(' '.join(_number(v) for v in (xi or (None,) * 3)))
            lines.append(f'{name:<{width}}' + ' '.join(row) + ' ' + _time(first))
        sample = self.recorder.sample(bags.BETA_TOPIC)
        xi = None if sample is None else sample[1]
        beta = ' '.join(_number(v) for v in (xi or (None,) * 3))
        lines.append(f'{"beta":<{width}}' + f'{beta:<{len(cells)}} ' + _time(sample)
                     + f'   ({self.config.body_frame.kind}, frame {self.config.body_frame_name})')
        return lines

    def header(self):
        """Return the header line of the plain output: frames, components, units."""
        topics = plotted_topics(self.config)
        point = next((t.point for t in topics if t.point is not None), None)
        frames = f'{POINTS[point]} frames' if point is not None else 'no link frames'
        return (f'{self._kind()}, {frames} and beta: <frame> v_x v_y {OMEGA} {UNITS}; '
                'sample at: the stamp of the samples shown')

    def line(self):
        """Return one plain line: beta and every plotted link frame, with its sample time."""
        parts = []
        for topic in plotted_topics(self.config):
            sample = self.recorder.sample(topic.topic)
            xi = None if sample is None else sample[1]
            label = 'beta' if topic.link is None else topic.frame_id
            parts.append(f'{label} ' + ' '.join(_number(v).strip() for v in
                                                (xi or (None,) * 3)))
        sample = self.recorder.sample(bags.BETA_TOPIC)
        return (self._status().split('   ')[0] + f' | sample at {_time(sample).strip()} s | '
                + ' | '.join(parts))

    def refresh(self, force=False):
        """Redraw if it is time (or ``force``)."""
        now = time.monotonic()
        if not force and now < self._next:
            return
        self._next = now + self.interval
        if not self.tty:
            started = self.recorder.latest.get(bags.BETA_TOPIC) is not None
            line = self.line() if started else None
            if line is not None and line != self._last_line:
                if self._last_line is None:
                    print(self.header(), file=self.stream)
                print(line, file=self.stream, flush=True)
                self._last_line = line
            return
        lines = self.table()
        if self._drawn:
            self.stream.write(f'\x1b[{self._drawn}F')
        self.stream.write(''.join(f'\x1b[2K{line}\n' for line in lines))
        self.stream.flush()
        self._drawn = len(lines)

"""
One tidy Parquet table per bag: a row per joint-state message, a column per number.

Columns (units in each field's ``unit`` metadata), in this order:

- ``t`` (s): the message's time, its header stamp or its bag time when the
  stamp is zero (as the bag tool takes it); ``bag_time`` (ns, int64);
- ``outcome``: ``published`` or why the node would not have published
  (``dropped``, ``waiting``, ``stale``, ... of
  :mod:`planar_kinematics.pipeline.runtime.update`), ``reason`` its one line (null
  when published);
- ``r.<joint>``, ``r_dot.<joint>`` (rad, rad/s; m, m/s for a prismatic joint):
  the shape and its rate the update used;
- ``<frame>.v_x``, ``<frame>.v_y`` (m/s), ``<frame>.omega`` (rad/s) for every
  published link frame (``<frame>`` as in ``/link_twists/<frame>``) and for
  ``beta``, in ``publish.representation`` like the twist topics;
- with ``odometry.enabled``: ``odom.x``, ``odom.y`` (m), ``odom.theta`` (rad),
  beta's pose in the world frame;
- one column per scalar output of :data:`SCALARS` the params file enables
  (``power``, W, with ``publish.power``; ``kinetic_energy``, J, with
  ``publish.kinetic_energy``);
- with ``publish.connection``: ``connection.<row>.<joint>`` (row ``v_x``,
  ``v_y``, ``omega``), the local connection A in the body frame.

A row of a joint state the node would not have published holds its ``t``,
``bag_time``, ``outcome`` and ``reason``, and null in every other column (NaN
in pandas): nothing was computed for it.  The table's metadata holds the
params file that produced it (``params``, its text, and ``params_path``), the
input bag (``source``) and the units again (``units``, JSON).
"""

from collections import namedtuple
import json
import os
from pathlib import Path

import numpy as np
from planar_kinematics.core.chain import PRISMATIC
from planar_kinematics.offline.bags import output_topics
from planar_kinematics.pipeline.runtime.update import PUBLISHED

TWIST = (('v_x', 'm/s'), ('v_y', 'm/s'), ('omega', 'rad/s'))
POSE = (('x', 'm'), ('y', 'm'), ('theta', 'rad'))

Scalar = namedtuple('Scalar', ['column', 'unit', 'enabled', 'value'])
Scalar.__doc__ = ('A scalar output of an update: column name, unit, ``enabled(config)`` and '
                  '``value(update)``.')
# The node's scalar outputs, one entry each: a new one is one more entry here.
SCALARS = (
    Scalar('power', 'W', lambda config: config.publish.power, lambda update: update.power),
    Scalar('kinetic_energy', 'J', lambda config: config.publish.kinetic_energy,
           lambda update: update.kinetic_energy),
)

Column = namedtuple('Column', ['name', 'unit'])
Column.__doc__ = 'A numeric column of a table: its name and unit.'


def _joint_units(config):
    """Return (unit of r, unit of r_dot) of each joint of the chain."""
    return [('m', 'm/s') if kind == PRISMATIC else ('rad', 'rad/s')
            for kind in config.chain.joint_types]


def layout(config):
    """
    Return the numeric :class:`Column` of a table of ``config``, after t, bag_time, outcome.

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
    """
    joints = list(zip(config.chain.joint_names, _joint_units(config)))
    columns = [Column(f'r.{name}', unit) for name, (unit, _) in joints]
    columns += [Column(f'r_dot.{name}', rate) for name, (_, rate) in joints]
    for topic in output_topics(config):
        frame = 'beta' if topic.point is None else topic.topic.rsplit('/', 1)[1]
        columns += [Column(f'{frame}.{axis}', unit) for axis, unit in TWIST]
    if config.odometry.enabled:
        columns += [Column(f'odom.{axis}', unit) for axis, unit in POSE]
    columns += [Column(s.column, s.unit) for s in SCALARS if s.enabled(config)]
    if config.publish.connection:
        units = iter(_connection_units(config))
        columns += [Column(f'connection.{row}.{name}', next(units))
                    for row, _ in TWIST for name in config.chain.joint_names]
    return columns


def _connection_units(config):
    """Return the units of A's entries, row-major (v_x, v_y, omega rows; joint columns)."""
    units = []
    for row in ('m', 'm', 'rad'):   # xi = -A r_dot: [A] = [xi] / [r_dot]
        for _, rate in _joint_units(config):
            joint = rate.split('/')[0]
            units.append('1' if row == joint else f'{row}/{joint}')
    return units


def row_values(config, topics, r, r_dot, update):
    """
    Return the numbers of one published update, in the order of :func:`layout`.

    The one place that reads an :class:`~planar_kinematics.pipeline.runtime.update.Update`
    (through its public fields links, beta, world, power, connection).

    :param topics: :func:`~planar_kinematics.offline.bags.output_topics` of ``config``
    """
    values = list(r) + list(r_dot)
    for topic in topics:
        values += list(update.beta if topic.point is None
                       else update.links[topic.point][topic.link])
    if config.odometry.enabled:
        values += list(update.world.pose)
    values += [s.value(update) for s in SCALARS if s.enabled(config)]
    if config.publish.connection:
        values += np.asarray(update.connection, dtype=float).reshape(-1).tolist()
    return values


class TableBuilder:
    """The rows of one bag's table, one per joint state, written once at the end."""

    def __init__(self, config, params_path, source):
        """
        Start an empty table of ``config``.

        :param params_path: the params file (its text goes into the metadata)
        :param source: the input bag (named in the metadata)
        """
        self.config = config
        self.params_path = Path(params_path)
        self.source = Path(source)
        self.columns = layout(config)
        self.topics = output_topics(config)
        self.t, self.bag_time, self.outcome, self.reason, self.rows = [], [], [], [], []
        self._nothing = [np.nan] * len(self.columns)

    def add(self, bag_time, t, pipeline, update):
        """Add the row of one joint state (bag time ns, time s, its Pipeline and Update)."""
        self.t.append(t)
        self.bag_time.append(bag_time)
        self.outcome.append(update.outcome)
        if update.outcome != PUBLISHED:
            self.reason.append(str(update.reason))
            self.rows.append(self._nothing)
            return
        self.reason.append(None)
        r, r_dot = shape_of(pipeline, update)
        self.rows.append(row_values(self.config, self.topics, r, r_dot, update))

    def table(self):
        """Return the :class:`pyarrow.Table` (nulls where nothing was computed)."""
        import pyarrow as pa
        values = np.array(self.rows, dtype=float).reshape(len(self.rows), len(self.columns))
        fields = [pa.field('t', pa.float64(), metadata={'unit': 's'}),
                  pa.field('bag_time', pa.int64(), metadata={'unit': 'ns'}),
                  pa.field('outcome', pa.string()), pa.field('reason', pa.string())]
        fields += [pa.field(c.name, pa.float64(), metadata={'unit': c.unit})
                   for c in self.columns]
        # A published update is finite (Pipeline's non_finite check): NaN marks "not computed".
        arrays = [pa.array(self.t, pa.float64()), pa.array(self.bag_time, pa.int64()),
                  pa.array(self.outcome, pa.string()), pa.array(self.reason, pa.string())]
        arrays += [pa.array(values[:, k], pa.float64(), mask=np.isnan(values[:, k]))
                   for k in range(len(self.columns))]
        metadata = {
            'params': self.params_path.read_text(encoding='utf-8'),
            'params_path': str(self.params_path),
            'source': str(self.source),
            'units': json.dumps({f.name: f.metadata[b'unit'].decode()
                                 for f in fields if f.metadata}),
        }
        return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=metadata))

    def write(self, path):
        """Write the table to ``path`` (Parquet, zstd)."""
        import pyarrow.parquet as pq
        pq.write_table(self.table(), os.fspath(path), compression='zstd')


def shape_of(pipeline, update):
    """
    Return (r, r_dot) of a published update, as the update used them.

    Read from the input tracker until the Update carries them; a joint held at
    zero rate (``joint_states.hold_stale``) is zero here as in the update.
    """
    r = getattr(update, 'r', None)
    r_dot = getattr(update, 'r_dot', None)
    inputs = pipeline.inputs
    if r is None:
        r = inputs.r
    if r_dot is None:
        r_dot = np.array(inputs.r_dot, dtype=float)
        if pipeline.config.joint_states.hold_stale:
            for name, _ in inputs.stale(pipeline.config.joint_states.timeout):
                r_dot[inputs.joint_index[name]] = 0.0
    return np.asarray(r, dtype=float).tolist(), np.asarray(r_dot, dtype=float).tolist()

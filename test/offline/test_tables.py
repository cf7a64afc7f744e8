"""
The bag tool's Parquet tables: read back with pandas and polars, checked against the bag.

A row per joint state: the published ones row for row against the output bag
the same run wrote (same stamps, the same doubles), r and r_dot against the
inputs the test wrote, the odometry against its own integration of the
table's beta velocity (g_{k+1} = g_k exp(xi_k dt), SE(2) in closed form,
written here), the connection against the swimmer's xi = -A r_dot; rows the
node would not have published hold nulls and their reason.
"""

import math

import numpy as np
import pytest
from support.model import Model, read_params_file
from support.tools import (CONFIG, input_records, JOINT_STATE, joint_state, read_bag, run_tool,
                           smooth_inputs, stamp_of, write_bag, xi_of)

pd = pytest.importorskip('pandas')
pl = pytest.importorskip('polars')
pq = pytest.importorskip('pyarrow.parquet')

TOOL = 'planar_kinematics_bag'
SWIMMER = CONFIG / 'three_link_swimmer.yaml'
VISCOUS = CONFIG / 'swimmer_viscous.yaml'
RP_ARM = CONFIG / 'rp_arm.yaml'


def column_of(topic):
    """Return the column prefix of an output topic: its frame, or beta."""
    return 'beta' if topic == '/body_frame/twist' else topic.rsplit('/', 1)[1]


def parquet_nulls(path):
    """Return {column: which rows are null} as the Parquet file holds them (NaN is no null)."""
    table = pq.read_table(path)
    return {name: table[name].is_null().to_numpy(zero_copy_only=False)
            for name in table.column_names}


def test_table_matches_the_output_bag_row_for_row(tmp_path):
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, 80, seed=7)
    # Twists stop at t[50]: the later joint states are stale (twist.timeout), not published.
    records = input_records(model, times, r, r_dot, xi, twist_until=times[50])
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', SWIMMER, source, tmp_path / 'out', '--table',
                      tmp_path / 'run.parquet')
    assert result.returncode == 0, result.stderr
    bag = read_bag(tmp_path / 'out')
    frames = [pd.read_parquet(tmp_path / 'run.parquet'),
              pl.read_parquet(tmp_path / 'run.parquet').to_pandas()]
    for table in frames:
        assert len(table) == len(times)   # one row per joint state
        published = table[table['outcome'] == 'published']
        assert 0 < len(published) < len(table)
        for topic, messages in bag.items():
            assert len(messages) == len(published)
            prefix = column_of(topic)
            values = published[[f'{prefix}.v_x', f'{prefix}.v_y', f'{prefix}.omega']]
            np.testing.assert_array_equal(values.to_numpy(),
                                          np.array([xi_of(m) for _, _, m in messages]))
            stamps = np.array([stamp_of(m) for _, _, m in messages])
            np.testing.assert_allclose(published['t'].to_numpy(),
                                       stamps[:, 0] + 1e-9 * stamps[:, 1], rtol=0, atol=1e-9)
        rows = published.index.to_numpy()
        np.testing.assert_array_equal(published[['r.alpha1', 'r.alpha2']].to_numpy(), r[rows])
        np.testing.assert_array_equal(published[['r_dot.alpha1', 'r_dot.alpha2']].to_numpy(),
                                      r_dot[rows])
        np.testing.assert_allclose(table['t'].to_numpy(), times, rtol=0, atol=1e-9)
        skipped = table[table['outcome'] != 'published']
        assert set(skipped['outcome']) == {'stale'}
        assert skipped['reason'].str.contains('twist.timeout').all()
        numbers = skipped.drop(columns=['t', 'bag_time', 'outcome', 'reason'])
        assert numbers.isna().all().all()
        assert published['reason'].isna().all()
        assert not published.drop(columns=['reason']).isna().any().any()
    # Nulls in the file itself, not NaN (which pandas' isna() would also pass).
    stale = (frames[0]['outcome'] != 'published').to_numpy()
    for name, null in parquet_nulls(tmp_path / 'run.parquet').items():
        if name in ('t', 'bag_time', 'outcome'):
            assert not null.any(), name
        elif name == 'reason':
            np.testing.assert_array_equal(null, ~stale, err_msg=name)
        else:
            np.testing.assert_array_equal(null, stale, err_msg=f'{name}: nulls where stale')


def test_units_and_params_file_in_the_metadata(tmp_path):
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 10)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool(TOOL, '--params', RP_ARM, source, '--table', tmp_path / 'arm.parquet')
    assert result.returncode == 0, result.stderr
    assert not (tmp_path / 'arm').exists()   # a table alone: no bag
    schema = pq.read_schema(tmp_path / 'arm.parquet')
    unit = {name: schema.field(name).metadata[b'unit'].decode()
            for name in schema.names if schema.field(name).metadata}
    joints = read_params_file(RP_ARM)
    assert joints['chain.joint_types'] == ['revolute', 'prismatic']
    alpha, delta = joints['chain.joint_names']
    assert unit[f'r.{alpha}'] == 'rad' and unit[f'r_dot.{alpha}'] == 'rad/s'
    assert unit[f'r.{delta}'] == 'm' and unit[f'r_dot.{delta}'] == 'm/s'
    assert unit['t'] == 's' and unit['beta.v_x'] == unit['beta.v_y'] == 'm/s'
    assert unit['beta.omega'] == 'rad/s'
    assert schema.metadata[b'params'].decode() == RP_ARM.read_text()
    assert schema.metadata[b'source'].decode() == str(source)


def exp_se2(xi, dt):
    """Return exp(xi dt) as (x, y, theta): the closed form of a constant body velocity."""
    v_x, v_y, omega = np.asarray(xi) * dt
    if abs(omega) < 1e-12:
        return np.array([v_x, v_y, omega])
    s, c = math.sin(omega) / omega, (1.0 - math.cos(omega)) / omega
    return np.array([s * v_x - c * v_y, c * v_x + s * v_y, omega])


def compose(g, h):
    """Return g h of two poses (x, y, theta)."""
    c, s = math.cos(g[2]), math.sin(g[2])
    return np.array([g[0] + c * h[0] - s * h[1], g[1] + s * h[0] + c * h[1], g[2] + h[2]])


def test_odometry_power_and_connection_columns(tmp_path):
    model = Model.from_file(VISCOUS)
    times, r, r_dot, _ = smooth_inputs(2, 40, seed=3)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool(TOOL, '--params', VISCOUS, source, '--output-dir', tmp_path / 'out',
                      '--format', 'parquet')
    assert result.returncode == 0, result.stderr
    assert 'odometry' not in result.stderr   # the table holds it
    assert sorted(path.name for path in (tmp_path / 'out').iterdir()) == ['in.parquet']
    table = pl.read_parquet(tmp_path / 'out' / 'in.parquet')
    assert (table['outcome'] == 'published').all()
    xi = table.select(['beta.v_x', 'beta.v_y', 'beta.omega']).to_numpy()
    pose = table.select(['odom.x', 'odom.y', 'odom.theta']).to_numpy()
    t = table['t'].to_numpy()
    for k in range(len(t) - 1):
        np.testing.assert_allclose(pose[k + 1], compose(pose[k], exp_se2(xi[k], t[k + 1] - t[k])),
                                   rtol=1e-12, atol=1e-12)
    # The swimmer's beta moves by its shape alone: xi_beta = -A_beta r_dot.
    names = ['alpha1', 'alpha2']
    A = np.stack([table.select([f'connection.{row}.{name}' for name in names]).to_numpy()
                  for row in ('v_x', 'v_y', 'omega')], axis=1)   # (M, 3, 2)
    rates = table.select([f'r_dot.{name}' for name in names]).to_numpy()
    np.testing.assert_allclose(xi, -np.einsum('mij,mj->mi', A, rates), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(rates, r_dot)
    assert (table['power'].to_numpy() >= 0.0).all()   # a viscous fluid only dissipates
    schema = pq.read_schema(tmp_path / 'out' / 'in.parquet')
    units = {name: schema.field(name).metadata[b'unit'].decode() for name in
             ('odom.x', 'odom.theta', 'power', 'connection.v_x.alpha1',
              'connection.omega.alpha2')}
    assert units == {'odom.x': 'm', 'odom.theta': 'rad', 'power': 'W',
                     'connection.v_x.alpha1': 'm/rad', 'connection.omega.alpha2': '1'}


def test_dropped_joint_state_is_a_row_of_nulls_with_its_reason(tmp_path):
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 6)
    records = input_records(model, times, r, r_dot)
    bad = joint_state(times[2] + 0.001, model.joint_names, [float('nan'), 0.1], [0.0, 0.0])
    records.insert(5, ('/joint_states', JOINT_STATE, times[2] + 0.001, bad))
    source = write_bag(tmp_path / 'in', records)
    result = run_tool(TOOL, '--params', RP_ARM, source, '--table', tmp_path / 'arm.parquet')
    assert result.returncode == 0, result.stderr
    table = pd.read_parquet(tmp_path / 'arm.parquet')
    assert len(table) == 7
    row = table.iloc[3]
    assert row['outcome'] == 'dropped' and 'non-finite' in row['reason']
    assert row.drop(['t', 'bag_time', 'outcome', 'reason']).isna().all()
    assert (table.drop(index=3)['outcome'] == 'published').all()
    # Nulls in the file, not NaN: pyarrow counts them (pandas' isna() passes NaN too).
    nulls = parquet_nulls(tmp_path / 'arm.parquet')
    for name in table.columns.drop(['t', 'bag_time', 'outcome', 'reason']):
        assert nulls[name].tolist() == [k == 3 for k in range(7)], f'{name}: {nulls[name]}'


@pytest.mark.parametrize('args, words', [
    (['--format', 'parquet'], '--format parquet goes with --output-dir'),
    (['--output-dir', 'D', '--table', 't.parquet'], '--table names one table'),
])
def test_table_usage_errors(tmp_path, args, words):
    model = Model.from_file(RP_ARM)
    times, r, r_dot, _ = smooth_inputs(2, 3)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool(TOOL, '--params', RP_ARM, source, tmp_path / 'o', *args, cwd=tmp_path)
    assert result.returncode == 2 and words in result.stderr, result.stderr

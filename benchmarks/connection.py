"""
Costs of every physics model: the node on the connection, batched A(r), set-ups, a table.

The node with twist.source connection, batched A(r), the min-perturbation set-up and a
measured connection table.

Four figures, each a ratio measured in one run (timings on a shared machine
are noisy; compare ratios, not absolute times), the first two for every
``physics.model`` (viscous, floating, perfect_fluid, wheeled on links 1, 5 and 10):

1. kinematics_node CPU per update with ``twist.source: connection`` against the
   same 10-link snake with ``topic`` (target <= 1.3), both fed joint states at
   a fixed rate by benchmarks/ros_driver.py (the topic node also gets a body
   twist every tenth message);
2. the batched local connection A(r) (the model's ``local_connection``) for 10^4
   shapes of a 10-link chain against the batched body-velocity path
   (``body_frame.body_velocities``) per configuration (target <= 3), both with
   one BLAS thread;
3. the minimum-perturbation set-up of a 3-link chain on a 31 x 31 grid, in
   seconds (target: a couple of seconds at most);
4. ``physics.model: table`` on a 5-link chain (4 joints) with 21^4 grid points
   (the viscous model's A tabulated in com_mean): the seconds to read, validate
   and build it, its size in MB, and its cost per update against the viscous
   model on the same chain, in the node (CPU per update, both twist.source
   connection, fed alike) and in the pipeline alone (``Pipeline.joint_state``)
   (target <= 1.3: within the node's usual per-update cost).

Run: ``.venv/bin/python benchmarks/connection.py [--duration 10] [--rate 500]``;
``--quick`` uses tiny sizes (the smoke test).  Last line:
``connection/topic node CPU N=10: viscous <r>, floating <r>, perfect_fluid <r>, wheeled <r>;
batch A(r)/body velocities M=<M> N=10: viscous <r>, ...; min-perturbation 3 links <P>x<P>:
<s> s; table 5 links 21^4: load <s> s, <MB> MB, node table/viscous <r>, update
table/viscous <r>``.
"""  # noqa: E501

import argparse
import os
import sys
import tempfile
import time

import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import min_perturbation as mp
from planar_kinematics.locomotion.connection import Drag, MODELS, physics_of, TABLE
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from threadpoolctl import threadpool_limits
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ros_driver import measure, snake_params, use_loopback  # noqa: E402, I100


def best_of(function, repeats):
    """Return the shortest wall time of ``repeats`` calls, in seconds."""
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


# physics.model -> its physics.* parameters for the 10-link snake (links named l1 .. l10 in
# the batch, link1 .. link10 in the node's params file).
OPTIONS = {'viscous': {}, 'floating': {}, 'perfect_fluid': {'fluid_density': 1000.0},
           'wheeled': {'wheels': [1, 5, 10]}}
# A table on nine joints would need points^9 nodes: the table has figure 4 of its own.
ANALYTIC = tuple(model for model in MODELS if model != TABLE)


def _physics_parameters(model, prefix):
    options = dict(OPTIONS[model])
    if 'wheels' in options:
        options['wheels'] = [f'{prefix}{i}' for i in options['wheels']]
    return {'model': model, **options}


def connection_params(base, physics, path):
    """Write the params file ``base`` with twist.source connection and ``physics``; return path."""
    with open(base) as stream:
        params = yaml.safe_load(stream)
    values = params['/**']['ros__parameters']
    values['twist']['source'] = 'connection'
    values['physics'] = physics
    # Connection mode subscribes joint_states reliable, depth 1000 (ros/qos.py), and
    # the driver publishes best effort: give it topic mode's profile, so that the two
    # modes differ by their computation only.
    values['qos_overrides'] = {'/joint_states': {'subscription': {
        'reliability': 'best_effort', 'depth': 5}}}
    with open(path, 'w') as stream:
        yaml.safe_dump(params, stream)
    return path


def node_ratio(args, directory):
    """
    Return {model: connection / topic CPU per update} of the 10-link node.

    The topic node runs before and after each model's (T, viscous, T, floating, ..., T)
    and each model is compared with the mean of its two neighbours: on a machine shared
    with other jobs the load drifts between runs.
    """
    topic = snake_params(10, directory)
    paths = {model: connection_params(topic, _physics_parameters(model, 'link'),
                                      os.path.join(directory, f'snake_10_{model}.yaml'))
             for model in ANALYTIC}

    def cpu(name, path):
        f = measure('node', path, args.rate, args.duration, warmup=args.warmup)
        source = 'topic' if name == 'topic' else f'connection ({name})'
        print(f'node twist.source {source:26} CPU {1e6 * f["cpu_per_update"]:8.1f} us/update, '
              f'answered {100 * f["answered"]:6.2f}%', flush=True)
        return f['cpu_per_update']
    ratios, before = {}, cpu('topic', topic)
    for model, path in paths.items():
        figure = cpu(model, path)
        after = cpu('topic', topic)
        ratios[model] = figure / (0.5 * (before + after))
        before = after
    return ratios


def batch_ratio(M, repeats):
    """Return (body velocities, {model: A(r)}) seconds per configuration, M shapes at N = 10."""
    N = 10
    chain = Chain.from_description([f'l{i + 1}' for i in range(N)], np.linspace(0.08, 0.12, N),
                                   [f'j{i}' for i in range(N - 1)])
    body_frame = BodyFrame.from_description(chain, 'com_mean')
    rng = np.random.default_rng(0)
    r = rng.uniform(-1.0, 1.0, (M, chain.n))
    r_dot = rng.normal(size=(M, chain.n))
    xi = rng.normal(size=(M, 3))
    functions = {'body': lambda: body_velocities(body_frame, r, r_dot, xi)}
    for model in ANALYTIC:
        options = _physics_parameters(model, 'l')
        del options['model']
        connection = physics_of(chain, model, **options).connection(chain)
        functions[model] = (lambda connection=connection: connection.local_connection(r))
    # Interleaved, best of each: a machine shared with other jobs slows all alike.
    best = dict.fromkeys(functions, float('inf'))
    with threadpool_limits(1):
        for _ in range(repeats):
            for name, function in functions.items():
                start = time.perf_counter()
                function()
                best[name] = min(best[name], time.perf_counter() - start)
    body = best.pop('body') / M
    figures = {model: seconds / M for model, seconds in best.items()}
    print(f'batch M={M} N=10: body velocities {1e6 * body:.2f} us/config, A(r) '
          + ', '.join(f'{model} {1e6 * A:.2f}' for model, A in figures.items()) + ' us/config',
          flush=True)
    return body, figures


def setup_seconds(points, repeats):
    """Return the min-perturbation set-up time of a 3-link chain (no cache)."""
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'])
    drag = Drag.from_description(chain)
    seconds = best_of(lambda: mp.compute_table(chain, drag, 'com_mean', 1.0, points), repeats)
    print(f'min-perturbation set-up, 3 links, {points}x{points} grid: {seconds:.3f} s',
          flush=True)
    return seconds


def _five_link_table(directory, points):
    """
    Tabulate the viscous 5-link swimmer's A in com_mean on points^4 shapes.

    :return: {'viscous': params file, 'table': params file}
    """
    base = snake_params(5, directory)
    paths = {'viscous': connection_params(base, {'model': 'viscous'},
                                          os.path.join(directory, 'five_link_viscous.yaml'))}
    viscous = config_from_file(paths['viscous'])
    axis = np.linspace(-1.0, 1.0, points)
    r = np.stack(np.meshgrid(*[axis] * 4, indexing='ij'), axis=-1)
    A = viscous.physics.connection.in_body_frame(viscous.body_frame.frame, r)   # (..., 3, 4)
    table = os.path.join(directory, f'five_link_{points}.npz')
    np.savez(table, r1=axis, r2=axis, r3=axis, r4=axis, A=np.moveaxis(A, (-2, -1), (0, 1)),
             frame=np.array('com_mean'))
    paths['table'] = connection_params(base, {'model': TABLE, 'connection_table': table},
                                       os.path.join(directory, 'five_link_table.yaml'))
    return paths, table


def _update_seconds(path, updates, repeats):
    """Return the best time per Pipeline.joint_state of a 5-link swimmer fed a gait."""
    config = config_from_file(path)
    names = list(config.chain.joint_names)
    k = np.arange(4)
    shapes = [(0.5 * np.sin(0.01 * i + 0.7 * k)).tolist() for i in range(updates)]
    rates = [np.cos(0.01 * i + 0.7 * k).tolist() for i in range(updates)]
    pipeline = Pipeline(config)

    def run():
        for i in range(updates):
            assert pipeline.joint_state(1.0 + 0.002 * i, names, shapes[i],
                                        rates[i]).outcome == PUBLISHED
    return best_of(run, repeats) / updates


def table_figures(args, directory):
    """Return (load s, MB, node table/viscous, update table/viscous) of the 5-link table."""
    paths, table = _five_link_table(directory, args.table_points)
    chain = config_from_file(paths['viscous']).chain
    load = best_of(lambda: physics_of(chain, TABLE, connection_table=table).connection(chain), 3)
    megabytes = os.path.getsize(table) / 2 ** 20
    updates = 200 if args.quick else 2000
    repeats = 2 if args.quick else 5
    with threadpool_limits(1):
        seconds = {name: _update_seconds(path, updates, repeats) for name, path in paths.items()}
    update = seconds['table'] / seconds['viscous']
    print(f'table 5 links {args.table_points}^4: load {load:.3f} s, {megabytes:.1f} MB; '
          f'Pipeline.joint_state viscous {1e6 * seconds["viscous"]:.1f} us, table '
          f'{1e6 * seconds["table"]:.1f} us', flush=True)
    cpu = {}
    for name in ('viscous', 'table', 'viscous_again'):
        f = measure('node', paths[name.replace('_again', '')], args.rate, args.duration,
                    warmup=args.warmup)
        cpu[name] = f['cpu_per_update']
        print(f'node 5 links {name:14} CPU {1e6 * f["cpu_per_update"]:8.1f} us/update, '
              f'answered {100 * f["answered"]:6.2f}%', flush=True)
    node = cpu['table'] / (0.5 * (cpu['viscous'] + cpu['viscous_again']))
    return load, megabytes, node, update


def main():
    """Measure the three figures and print the summary line."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=10.0, help='node: measured seconds')
    parser.add_argument('--rate', type=float, default=500.0, help='node: input rate in Hz')
    parser.add_argument('--warmup', type=float, default=2.0, help='node: unmeasured seconds')
    parser.add_argument('--shapes', type=int, default=10_000, help='batch: configurations')
    parser.add_argument('--points', type=int, default=31, help='min-perturbation grid')
    parser.add_argument('--table-points', type=int, default=21, help='table: points per axis')
    parser.add_argument('--domain', type=int, default=74)
    parser.add_argument('--quick', action='store_true', help='tiny sizes (smoke test)')
    args = parser.parse_args()
    if args.quick:
        args.duration, args.warmup, args.rate = 0.5, 0.3, 200.0
        args.shapes, args.points, args.table_points = 512, 11, 5
    use_loopback(args.domain)
    repeats = 2 if args.quick else 15
    body, A = batch_ratio(args.shapes, repeats)
    seconds = setup_seconds(args.points, 1 if args.quick else 3)
    with tempfile.TemporaryDirectory() as directory:
        ratios = node_ratio(args, directory)
        load, megabytes, table_node, table_update = table_figures(args, directory)
    node = ', '.join(f'{model} {ratio:.2f}' for model, ratio in ratios.items())
    batch = ', '.join(f'{model} {a / body:.2f}' for model, a in A.items())
    print(f'connection/topic node CPU N=10: {node}; batch A(r)/body velocities '
          f'M={args.shapes} N=10: {batch}; min-perturbation 3 links '
          f'{args.points}x{args.points}: {seconds:.2f} s; table 5 links {args.table_points}^4: '
          f'load {load:.2f} s, {megabytes:.1f} MB, node table/viscous {table_node:.2f}, '
          f'update table/viscous {table_update:.2f}')


if __name__ == '__main__':
    main()

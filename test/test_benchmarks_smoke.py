"""
Smoke-test the benchmark scripts: each runs with --quick and ends in its summary line.

No timing is asserted; the scripts only have to run to completion and print
their last line in the documented format.
"""

import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT / 'benchmarks'
RATIO = r'\d+\.\d{2}'


def run_quick(script, *args):
    """Run a benchmark script briefly (--quick); return its stdout lines after checking exit 0."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(filter(None, [str(ROOT), env.get('PYTHONPATH')]))
    args = args or ('--quick',)
    result = subprocess.run([sys.executable, str(BENCHMARKS / script), *args],
                            cwd=ROOT, env=env, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, \
        f'{script} --quick exited {result.returncode}:\n{result.stdout}\n{result.stderr}'
    lines = result.stdout.strip().splitlines()
    assert lines, f'{script} --quick printed nothing'
    return lines


LOAD = r'\((idle|loaded: \d+ busy process(es)?)\)'


@pytest.mark.parametrize('load', [(), ('--load',)], ids=['idle', 'loaded'])
def test_core_vs_pinocchio_quick(load):
    pytest.importorskip('pinocchio')
    lines = run_quick('core_vs_pinocchio.py', '--quick', *load)
    pattern = rf'core/pinocchio single N=10: {RATIO}; batch M=1e4 N=10: {RATIO} {LOAD}'
    assert re.fullmatch(pattern, lines[-1]), lines[-1]
    assert ('(loaded: ' in lines[-1]) == bool(load)


def test_scaling_quick():
    lines = run_quick('scaling.py')
    assert re.fullmatch(rf'per-link cost N=300/N=30: {RATIO}', lines[-1]), lines[-1]


def test_node_cost_briefly():
    # conftest.py has set a domain of this run's own and LOCALHOST discovery.
    lines = run_quick('node_cost.py', '--duration', '0.5', '--warmup', '0.3', '--rate', '200',
                      '--domain', os.environ['ROS_DOMAIN_ID'])
    ms = r'(\d+\.\d{2}|nan) ms'
    pattern = (rf'node/relay CPU per update N=10: {RATIO}; N=30: {RATIO}; answered: [\d.]+%; '
               rf'p99 N=10: {ms}; N=30: {ms} \(idle\)')
    assert re.fullmatch(pattern, lines[-1]), lines[-1]
    assert any('p99.9 ms' in line for line in lines)


def test_node_cost_rounds_briefly():
    lines = run_quick('node_cost.py', '--duration', '0.3', '--warmup', '0.3', '--rate', '200',
                      '--sizes', '10', '--rounds', '2', '--domain', os.environ['ROS_DOMAIN_ID'])
    rows = [line.split()[0] for line in lines[2:] if line.split()[0] in ('relay', 'node')]
    assert rows == ['relay', 'node', 'relay', 'node'], lines
    # A warning may follow it, when the relay could not keep up on a busy machine.
    found = [re.fullmatch(rf'node/relay N=10 per round: ({RATIO}), ({RATIO})', line)
             for line in lines]
    per_round = next(filter(None, found), None)
    assert per_round, lines
    median = re.fullmatch(rf'node/relay CPU per update N=10: ({RATIO}); .*', lines[-1])
    # The median of two rounds is their mean.
    expected = (float(per_round.group(1)) + float(per_round.group(2))) / 2
    assert median and abs(float(median.group(1)) - expected) <= 0.006, lines


def test_node_cost_alternatives_loaded_briefly():
    lines = run_quick('node_cost.py', '--duration', '0.5', '--warmup', '0.3', '--rate', '200',
                      '--sizes', '10', '--load', '--alternatives',
                      '--domain', os.environ['ROS_DOMAIN_ID'])
    assert re.fullmatch(r'node/relay CPU per update N=10: \d+\.\d{2}; answered: [\d.]+%; '
                        rf'p99 N=10: (\d+\.\d{{2}}|nan) ms {LOAD}', lines[-1]), lines[-1]
    assert '(loaded: ' in lines[-1]
    labels = {line.split()[0] for line in lines[2:-1]}
    assert {'relay', 'node', 'depth50', 'single', 'floor'} <= labels, lines


def test_node_cost_odometry_loaded_briefly():
    lines = run_quick('node_cost.py', '--odometry', '--load', '--busy', '2', '--duration', '0.5',
                      '--rate', '100', '--domain', os.environ['ROS_DOMAIN_ID'])
    one = r'odometry {}: answered [\d.]+%, gaps \d+ \(\d+ missed\), error (\d+\.\d{{3}}|nan) mm'
    pattern = '; '.join(one.format(label) for label in ('sensor5', 'reliable100', 'default'))
    assert re.fullmatch(rf'{pattern} \(loaded: 2 busy processes\)', lines[-1]), lines[-1]


def test_soak_briefly():
    lines = run_quick('soak.py', '--duration', '0.5', '--warmup', '0.3', '--rate', '200',
                      '--domain', os.environ['ROS_DOMAIN_ID'])
    assert re.fullmatch(r'RSS start: [\d.]+ MiB; end: [\d.]+ MiB; growth: [-+][\d.]+ MiB; '
                        r'dropped: \d+ of \d+', lines[-1]), lines[-1]


@pytest.mark.parametrize('load', [(), ('--load',)], ids=['idle', 'loaded'])
def test_bag_throughput_quick(load):
    lines = run_quick('bag_throughput.py', '--quick', *load)
    pattern = rf'bag tool/floor CPU N=10, 600 joint states: {RATIO} {LOAD}'
    assert re.fullmatch(pattern, lines[-1]), lines[-1]
    assert any(line.startswith('tool ') for line in lines)


def test_bag_corpus_quick():
    pytest.importorskip('distributed')
    lines = run_quick('bag_corpus.py', '--quick')
    pattern = (rf'bag corpus 8 bags x 50 joint states: 1 worker [\d.]+ bags/s, 2 workers '
               rf'[\d.]+ bags/s, 2/1: {RATIO}')
    assert re.fullmatch(pattern, lines[-1]), lines[-1]


def test_fleet_briefly():
    lines = run_quick('fleet.py', '--nodes', '2', '--duration', '0.5', '--warmup', '0.3',
                      '--domain', os.environ['ROS_DOMAIN_ID'])
    assert re.fullmatch(rf'fleet K=2 at 200 Hz: answered min [\d.]+%; p99 max (\d+\.\d{{2}}|nan) '
                        rf'ms; cross-talk: 0 {LOAD}', lines[-1]), lines[-1]
    assert sum(line.startswith('robot') for line in lines) == 2


def test_fleet_check_catches_a_miswired_node():
    # The last node gets robot0's frame prefix and joint_states: its outputs
    # answer another namespace's inputs under another robot's prefix.
    lines = run_quick('fleet.py', '--nodes', '2', '--duration', '0.5', '--warmup', '0.3',
                      '--miswire', '--domain', os.environ['ROS_DOMAIN_ID'])
    count = int(re.search(r'cross-talk: (\d+)', lines[-1]).group(1))
    assert count > 0, lines
    assert any(line.startswith('CROSS-TALK: robot1') for line in lines), lines


def test_connection_quick():
    lines = run_quick('connection.py', '--quick', '--domain', os.environ['ROS_DOMAIN_ID'])
    models = ', '.join(f'{model} {RATIO}' for model in
                       ('viscous', 'floating', 'perfect_fluid', 'wheeled'))
    pattern = (rf'connection/topic node CPU N=10: {models}; batch A\(r\)/body velocities '
               rf'M=512 N=10: {models}; min-perturbation 3 links 11x11: [\d.]+ s; '
               rf'table 5 links 5\^4: load [\d.]+ s, [\d.]+ MB, node table/viscous {RATIO}, '
               rf'update table/viscous {RATIO}')
    assert re.fullmatch(pattern, lines[-1]), lines[-1]


def test_com_offsets_quick():
    lines = run_quick('com_offsets.py')
    pattern = rf'offsets/diagonal N=10: one {RATIO}; batch M=256 A {RATIO}; metric {RATIO}'
    assert re.fullmatch(pattern, lines[-1]), lines[-1]

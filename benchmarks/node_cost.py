"""
Input-to-output latency and CPU per update of kinematics_node at 1 kHz, against a relay.

In one run, for a 10-link and a 30-link snake (medial frames + body frame),
each subject runs in its own process fed at a fixed rate (default 1 kHz);
reported per subject: CPU seconds per update (from /proc of the subject),
fraction of inputs answered, latency p50/p99/p99.9 from the input's stamp to
the receipt of its body_frame/twist, RSS.  Subjects: ``relay`` (a naive
zero-compute relay, benchmarks/relay.py) and ``node``; ``--alternatives``
adds the node with a deeper joint_states queue (``depth50``: a qos_overrides
entry) and on rclpy's SingleThreadedExecutor (``single``) instead of the
EventsExecutor, to choose the defaults on figures.  With ``--load`` every core
but one runs a busy process meanwhile.  Targets: p99 <= 2 ms idle, answered
>= 99.5 % loaded.

Run: ``.venv/bin/python benchmarks/node_cost.py [--duration 10] [--rate 1000] [--load]
[--alternatives]``.  The last line is ``node/relay CPU per update N=10: <r>;
N=30: <r>; answered: <min %>; p99 N=10: <ms> ms; N=30: <ms> ms (<load>)``.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from load import busy_cores, busy_count, describe  # noqa: E402
from ros_driver import measure, snake_params, use_loopback  # noqa: E402

WARMUP = 2.0
# subject label -> (subject of ros_driver.measure, joint_states depth or None)
SUBJECTS = {'relay': ('relay', None), 'node': ('node', None)}
ALTERNATIVES = {'depth50': ('node', 50), 'single': ('node:single', None)}


def main():
    """Measure every subject for both chain sizes and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=10.0,
                        help='measured seconds per subject and size')
    parser.add_argument('--rate', type=float, default=1000.0, help='input rate in Hz')
    parser.add_argument('--sizes', type=int, nargs='+', default=[10, 30])
    parser.add_argument('--warmup', type=float, default=WARMUP, help='unmeasured seconds first')
    parser.add_argument('--domain', type=int, default=73)
    parser.add_argument('--load', action='store_true',
                        help='measure beside one busy process per core but one')
    parser.add_argument('--alternatives', action='store_true',
                        help='also the node with joint_states depth 50 and on the '
                        'SingleThreadedExecutor')
    args = parser.parse_args()
    use_loopback(args.domain)
    subjects = dict(SUBJECTS, **(ALTERNATIVES if args.alternatives else {}))
    results = {}
    with tempfile.TemporaryDirectory() as directory, \
            busy_cores(busy_count() if args.load else 0) as load:
        print(f'{describe(load)}; {args.rate:g} Hz for {args.duration:g} s per subject')
        print(f'{"subject":8} {"N":>3} {"rate Hz":>8} {"CPU us/update":>14} {"answered":>9} '
              f'{"p50 ms":>7} {"p99 ms":>7} {"p99.9 ms":>8} {"RSS MiB":>8}')
        for N in args.sizes:
            for label, (subject, depth) in subjects.items():
                params = snake_params(N, directory, input_depth=depth, tag=f'_{label}')
                f = measure(subject, params, args.rate, args.duration, warmup=args.warmup)
                results[label, N] = f
                print(f'{label:8} {N:3d} {f["rate"]:8.1f} {1e6 * f["cpu_per_update"]:14.1f} '
                      f'{100 * f["answered"]:8.2f}% {f["p50"]:7.2f} {f["p99"]:7.2f} '
                      f'{f["p999"]:8.2f} {f["rss_end"]:8.1f}', flush=True)
    cpu = {key: f['cpu_per_update'] for key, f in results.items()}
    ratios = '; '.join(f'N={N}: {cpu["node", N] / cpu["relay", N]:.2f}' for N in args.sizes)
    answered = min(results['node', N]['answered'] for N in args.sizes)
    p99 = '; '.join(f'N={N}: {results["node", N]["p99"]:.2f} ms' for N in args.sizes)
    print(f'node/relay CPU per update {ratios}; answered: {100 * answered:.2f}%; '
          f'p99 {p99} ({describe(load)})')


if __name__ == '__main__':
    main()

"""
CPU per update of kinematics_node versus a naive zero-compute relay.

In one run, for a 10-link and a 30-link snake (medial frames + body frame),
each subject runs in its own process fed at a fixed rate (default 500 Hz);
reported per subject: CPU seconds per update (from /proc of the subject),
fraction of inputs answered, latency p50/p99 from stamp to receipt, RSS.

Run: ``.venv/bin/python benchmarks/node_cost.py [--duration 10] [--rate 500]``.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ros_driver import measure, snake_params, use_loopback  # noqa: E402

WARMUP = 2.0


def main():
    """Measure both subjects for both chain sizes and print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=10.0,
                        help='measured seconds per subject and size')
    parser.add_argument('--rate', type=float, default=500.0, help='input rate in Hz')
    parser.add_argument('--sizes', type=int, nargs='+', default=[10, 30])
    parser.add_argument('--warmup', type=float, default=WARMUP, help='unmeasured seconds first')
    parser.add_argument('--domain', type=int, default=73)
    args = parser.parse_args()
    use_loopback(args.domain)
    results = {}
    with tempfile.TemporaryDirectory() as directory:
        print(f'{"subject":8} {"N":>3} {"rate Hz":>8} {"CPU us/update":>14} {"answered":>9} '
              f'{"p50 ms":>7} {"p99 ms":>7} {"RSS MiB":>8}')
        for N in args.sizes:
            params = snake_params(N, directory)
            for subject in ('relay', 'node'):
                f = measure(subject, params, args.rate, args.duration, warmup=args.warmup)
                results[subject, N] = f
                print(f'{subject:8} {N:3d} {f["rate"]:8.1f} {1e6 * f["cpu_per_update"]:14.1f} '
                      f'{100 * f["answered"]:8.2f}% {f["p50"]:7.2f} {f["p99"]:7.2f} '
                      f'{f["rss_end"]:8.1f}', flush=True)
    cpu = {key: f['cpu_per_update'] for key, f in results.items()}
    ratios = '; '.join(f'N={N}: {cpu["node", N] / cpu["relay", N]:.2f}' for N in args.sizes)
    answered = min(results['node', N]['answered'] for N in args.sizes)
    print(f'node/relay CPU per update {ratios}; answered: {100 * answered:.2f}%')


if __name__ == '__main__':
    main()

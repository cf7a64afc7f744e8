"""
Soak: kinematics_node fed at 1 kHz for a long time; RSS growth and dropped answers.

Reports the node's RSS at the start and the end of the measured window, its
growth, and how many inputs were not answered.  Target: growth < 5 MB over
10 minutes.

Run: ``.venv/bin/python benchmarks/soak.py [--duration 600] [--rate 1000] [--links 10]``.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ros_driver import measure, snake_params, use_loopback  # noqa: E402

WARMUP = 5.0


def main():
    """Run the soak and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=600.0, help='measured seconds')
    parser.add_argument('--rate', type=float, default=1000.0, help='input rate in Hz')
    parser.add_argument('--links', type=int, default=10, help='links of the snake')
    parser.add_argument('--warmup', type=float, default=WARMUP, help='unmeasured seconds first')
    parser.add_argument('--domain', type=int, default=74)
    args = parser.parse_args()
    use_loopback(args.domain)
    with tempfile.TemporaryDirectory() as directory:
        f = measure('node', snake_params(args.links, directory), args.rate, args.duration,
                    warmup=args.warmup)
    dropped = f['updates'] - round(f['answered'] * f['updates'])
    growth = f['rss_end'] - f['rss_start']
    print(f'inputs {f["updates"]} at {f["rate"]:.1f} Hz over {args.duration:.0f} s, '
          f'CPU {1e6 * f["cpu_per_update"]:.1f} us/update, '
          f'latency p50 {f["p50"]:.2f} ms p99 {f["p99"]:.2f} ms')
    print(f'RSS start: {f["rss_start"]:.2f} MiB; end: {f["rss_end"]:.2f} MiB; '
          f'growth: {growth:+.2f} MiB; dropped: {dropped} of {f["updates"]}')


if __name__ == '__main__':
    main()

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
EventsExecutor, to choose the defaults on figures, and ``floor``: the relay
with the node's executor and bytes in and out (``relay.py --floor``), the least
rclpy and the middleware cost for this traffic.  With ``--load`` every core
but one runs a busy process meanwhile (``--busy N``: N of them).  Targets: p99
<= 2 ms idle, answered >= 99.5 % loaded.  A relay that answers less than 98 %
cannot keep up on the machine: its CPU per update is then the share it was
given, short of its cost by about the fraction it missed, and the output
warns that the ratio is not of its cost at that ``--rate``.

``--odometry`` measures loss instead: the demo's swimmer (config/swimmer_viscous.yaml:
twist.source connection, odometry on) fed a serpenoid gait at ``--rate``, with
the joint_states subscription as the node chooses it (``default``: reliable,
depth planar_kinematics.ros.qos.LOSSLESS_DEPTH) and as qos_overrides make it:
the sensor-data profile (best effort, depth 5) and reliable depth 100.  Per
subject: answered %, the gaps and missed messages the node reported on
/diagnostics, and the error of its last odometry against the offline pipeline
fed every message sent (what it would publish had it lost none).

Run: ``.venv/bin/python benchmarks/node_cost.py [--duration 10] [--rate 1000] [--load]
[--busy N] [--alternatives] [--rounds K] [--odometry]``.  On a machine whose speed
drifts between subjects (a shared VM), ``--rounds K`` measures every subject K
times in turn and takes the median of the K node/relay ratios of the rounds.
The last line is ``node/relay CPU per update N=10: <r>; N=30: <r>; answered: <min
%>; p99 N=10: <ms> ms; N=30: <ms> ms (<load>)`` (with rounds: the median ratio and
p99, the least answered); with ``--odometry``: ``odometry <subject>: answered <%>, gaps <n>
(<missed> missed), error <mm> mm; ... (<load>)``.
"""

import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from load import busy_cores, busy_count, describe  # noqa: E402
from ros_driver import (measure, measure_odometry, snake_params, swimmer_params,  # noqa: E402
                        use_loopback)

WARMUP = 2.0
# The relay's answered fraction below which it is starved: its CPU per update is then
# what it got, short of its cost by about the fraction it did not answer.
KEPT_UP = 0.98
# subject label -> (subject of ros_driver.measure, joint_states depth or None)
SUBJECTS = {'relay': ('relay', None), 'node': ('node', None)}
ALTERNATIVES = {'depth50': ('node', 50), 'single': ('node:single', None),
                'floor': ('relay:floor', None)}
# --odometry: subject label -> joint_states (reliability, depth), None: the node's choice
QOS_SUBJECTS = {'sensor5': ('best_effort', 5), 'reliable100': ('reliable', 100),
                'default': None}


def main():
    """Measure every subject for both chain sizes and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=10.0,
                        help='measured seconds per subject and size')
    parser.add_argument('--rate', type=float, default=1000.0, help='input rate in Hz')
    parser.add_argument('--sizes', type=int, nargs='+', default=[10, 30])
    parser.add_argument('--warmup', type=float, default=WARMUP, help='unmeasured seconds first')
    parser.add_argument('--rounds', type=int, default=1,
                        help='measure every subject this many times, in turn; the ratio is the '
                        "median of the rounds' node/relay ratios")
    parser.add_argument('--domain', type=int, default=73)
    parser.add_argument('--load', action='store_true',
                        help='measure beside one busy process per core but one')
    parser.add_argument('--busy', type=int, default=None,
                        help='with --load: this many busy processes (default: one per core '
                        'but one)')
    parser.add_argument('--alternatives', action='store_true',
                        help='also the node with joint_states depth 50 and on the '
                        'SingleThreadedExecutor')
    parser.add_argument('--odometry', action='store_true',
                        help='measure loss with odometry on for three joint_states QoS')
    args = parser.parse_args()
    if args.rounds < 1:
        parser.error(f'--rounds {args.rounds}: at least one round is needed')
    use_loopback(args.domain)
    busy = (busy_count() if args.busy is None else args.busy) if args.load else 0
    if args.odometry:
        odometry(args, busy)
        return
    subjects = dict(SUBJECTS, **(ALTERNATIVES if args.alternatives else {}))
    results = {}
    with tempfile.TemporaryDirectory() as directory, \
            busy_cores(busy) as load:
        print(f'{describe(load)}; {args.rate:g} Hz for {args.duration:g} s per subject')
        print(f'{"subject":8} {"N":>3} {"rate Hz":>8} {"CPU us/update":>14} {"answered":>9} '
              f'{"p50 ms":>7} {"p99 ms":>7} {"p99.9 ms":>8} {"RSS MiB":>8}')
        for N in args.sizes:
            for _ in range(args.rounds):
                for label, (subject, depth) in subjects.items():
                    params = snake_params(N, directory, input_depth=depth, tag=f'_{label}')
                    f = measure(subject, params, args.rate, args.duration, warmup=args.warmup)
                    results.setdefault((label, N), []).append(f)
                    print(f'{label:8} {N:3d} {f["rate"]:8.1f} {1e6 * f["cpu_per_update"]:14.1f} '
                          f'{100 * f["answered"]:8.2f}% {f["p50"]:7.2f} {f["p99"]:7.2f} '
                          f'{f["p999"]:8.2f} {f["rss_end"]:8.1f}', flush=True)
    # Each round's node against the relay measured beside it, the median of the rounds.
    ratio = {N: [node['cpu_per_update'] / relay['cpu_per_update'] for node, relay in
                 zip(results['node', N], results['relay', N])] for N in args.sizes}
    if args.rounds > 1:
        for N in args.sizes:
            print(f'node/relay N={N} per round: ' + ', '.join(f'{r:.2f}' for r in ratio[N]))
    ratios = '; '.join(f'N={N}: {statistics.median(ratio[N]):.2f}' for N in args.sizes)
    answered = min(f['answered'] for N in args.sizes for f in results['node', N])
    p99 = '; '.join(f'N={N}: {statistics.median(f["p99"] for f in results["node", N]):.2f} ms'
                    for N in args.sizes)
    for N in args.sizes:
        relay = min(f['answered'] for f in results['relay', N])
        if relay < KEPT_UP:
            # Starved, the relay's CPU per update is the share it got, not what it needs.
            print(f'WARNING N={N}: the relay answered {100 * relay:.2f}% at {args.rate:g} Hz: '
                  'this machine cannot run it at that rate, so the ratio is not of its cost; '
                  'measure at a --rate it keeps up with')
    print(f'node/relay CPU per update {ratios}; answered: {100 * answered:.2f}%; '
          f'p99 {p99} ({describe(load)})')


def odometry(args, busy):
    """Measure answered %, reported gaps and odometry error per joint_states QoS."""
    results = {}
    with tempfile.TemporaryDirectory() as directory, busy_cores(busy) as load:
        print(f'{describe(load)}; swimmer with odometry at {args.rate:g} Hz for '
              f'{args.duration:g} s per subject')
        print(f'{"subject":12} {"sent":>6} {"answered":>9} {"gaps":>5} {"missed":>7} '
              f'{"error mm":>9} {"error %":>8}')
        for label, qos in QOS_SUBJECTS.items():
            f = measure_odometry(swimmer_params(directory, qos, tag=f'_{label}'), args.rate,
                                 args.duration)
            results[label] = f
            print(f'{label:12} {f["sent"]:6d} {100 * f["answered"]:8.2f}% {f["gaps"]:5d} '
                  f'{f["missed"]:7d} {1e3 * f["error"]:9.3f} '
                  f'{100 * f["error"] / f["distance"]:7.3f}%', flush=True)
    print('; '.join(f'odometry {label}: answered {100 * f["answered"]:.2f}%, gaps {f["gaps"]} '
                    f'({f["missed"]} missed), error {1e3 * f["error"]:.3f} mm'
                    for label, f in results.items()) + f' ({describe(load)})')


if __name__ == '__main__':
    main()

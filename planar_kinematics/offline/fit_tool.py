"""
planar_kinematics_fit: measure a local connection from recordings, into a table for the node.

::

    planar_kinematics_fit --params P.yaml BAG [BAG ...] (--pose-topic T | --twist-topic T)
        [--pose-frame FRAME] --range R --points K --out table.npz [--jobs J | --scheduler ADDR]

Reads each bag's joint states and the world poses (PoseStamped,
PoseWithCovarianceStamped, Odometry or TFMessage) or body twists (TwistStamped)
of one chain frame, aligns them (:mod:`planar_kinematics.offline.streams`),
fits A(r) on a K^n grid over +-R (:mod:`planar_kinematics.offline.fit`), prints
how well the fit predicts held-out samples and writes the ``.npz`` that
``physics.model: table`` loads (``physics.connection_table``).
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import multiprocessing
import os
from pathlib import Path
import sys
import uuid

import numpy as np
from planar_kinematics.offline import cli, corpus, fit, streams
from planar_kinematics.offline.bags import BagError
from planar_kinematics.offline.corpus import ClusterError
from planar_kinematics.offline.errors import InputError
from planar_kinematics.pipeline.config.parameters import config_from_file

PROG = 'planar_kinematics_fit'


class FitVerb(cli.Verb):
    """The fit as one command: its arguments and its run."""

    summary = 'Fit the local connection A(r) of a chain to recordings of its motion.'
    errors = (BagError, ClusterError)

    def add_arguments(self, parser):
        """Add the fit's arguments to ``parser``."""
        defaults = fit.Options()
        cli.add_params(parser, "the node's params file of the recorded chain")
        parser.add_argument('bags', nargs='+', metavar='BAG', help='rosbag2 recordings')
        body = parser.add_mutually_exclusive_group(required=True)
        body.add_argument('--pose-topic', metavar='TOPIC', help='world poses of the pose frame '
                          '(PoseStamped, PoseWithCovarianceStamped, Odometry or TFMessage)')
        body.add_argument('--twist-topic', metavar='TOPIC', help='measured body twists of the '
                          'pose frame (TwistStamped or TwistWithCovarianceStamped)')
        parser.add_argument('--pose-frame', default=streams.BETA, metavar='FRAME',
                            help='the chain frame the poses or twists are of: beta (the params '
                            "file's body frame, default), a link name (its medial frame), "
                            '<link>_proximal or <link>_distal')
        parser.add_argument('--tf-child', default=None, metavar='FRAME_ID',
                            help="with a TFMessage topic: the transform's child_frame_id "
                            "(default: the topic's only child)")
        parser.add_argument('--joint-states', default=defaults.joint_topic, metavar='TOPIC',
                            help='the JointState topic (default: %(default)s)')
        parser.add_argument('--range', dest='extent', type=float, required=True, metavar='R',
                            help='the grid spans +-R in every joint (rad, m for prismatic)')
        parser.add_argument('--points', type=int, required=True, metavar='K',
                            help='grid points per joint (K^n in all)')
        parser.add_argument('--out', required=True, metavar='TABLE.npz', type=cli.suffixed('.npz'),
                            help='the table to write (physics.connection_table)')
        parser.add_argument('--frame', default=None, help='body frame type of the table: '
                            "centered, com_mean or principal_axes (default: the params file's "
                            'body_frame.type when it is one of these without offset, else '
                            'centered)')
        parser.add_argument('--rates', choices=streams.RATES, default=defaults.rates,
                            help='joint rates: smoothed (local quadratic of the positions, '
                            'non-causal, default), recorded (the JointState velocities) or '
                            "node (the node's own causal estimator)")
        parser.add_argument('--window', type=float, default=defaults.window, metavar='S',
                            help='half-width of the local polynomial of every stream, s '
                            '(default: %(default)s)')
        parser.add_argument('--bandwidth', type=float, default=defaults.bandwidth,
                            metavar='B', help='kernel width in grid spacings (default: '
                            '%(default)s)')
        parser.add_argument('--degree', type=int, choices=(1, 2), default=defaults.degree,
                            help='the local polynomial in the shape about each grid point: 2 '
                            '(quadratic, default) or 1 (affine: less memory, more bias)')
        parser.add_argument('--min-samples', type=int, default=defaults.min_samples,
                            metavar='N', help='samples within half a spacing of a grid point '
                            'for an estimate there (default: %(default)s)')
        parser.add_argument('--jobs', '-j', type=int, default=1, metavar='J',
                            help='bags read in parallel processes (default: %(default)s)')
        parser.add_argument('--scheduler', metavar='ADDRESS', default=None,
                            help='read and reduce the bags on the Dask cluster of this scheduler')
        parser.add_argument('--progress', action=argparse.BooleanOptionalAction, default=None,
                            help='progress bars (default: on a terminal)')

    def main(self, args):
        """Run the fit; return the exit status."""
        if args.jobs < 1:
            raise cli.CommandError(f'--jobs {args.jobs}: at least 1')
        config = config_from_file(args.params)
        options = fit.Options(
            pose_topic=args.pose_topic, twist_topic=args.twist_topic, pose_frame=args.pose_frame,
            tf_child=args.tf_child, joint_topic=args.joint_states, rates=args.rates,
            window=args.window, extent=args.extent, points=args.points,
            bandwidth=args.bandwidth, min_samples=args.min_samples, frame=args.frame,
            degree=args.degree)
        check(config, options)
        progress = sys.stderr.isatty() if args.progress is None else args.progress
        params = os.path.abspath(args.params)
        bags = [os.path.abspath(bag) for bag in args.bags]
        if args.scheduler is not None:
            results = on_cluster(params, bags, options, args.scheduler, progress)
        else:
            results = locally(params, bags, options, args.jobs, progress)
        failed = [result.error for result in results if result.error is not None]
        for line in failed:
            print(f'{PROG}: error: {line}', file=sys.stderr)
        if failed and len(bags) > 1:
            print(f'{PROG}: {len(failed)} of {len(bags)} bags failed: no table written',
                  file=sys.stderr)
        if failed:
            return 1
        with np.errstate(all='ignore'):   # the figures are checked finite by the table
            result = fit.combine(results, config, options)
        report(result, config, options)
        written(args.out, result, config, options)
        print(f'{PROG}: wrote {args.out}')
        return 0


def check(config, options):
    """Refuse, before any bag is read, what no bag can make right."""
    if not config.chain.mobile:
        raise InputError('the local connection needs chain.base mobile: a fixed chain does not '
                         'locomote')
    streams.frame_of(config, options.pose_frame)
    fit.table_frame(config, options.frame)
    fit.grid_of(config.chain.n, options.extent, options.points, options.bandwidth)
    fit.check_size(config.chain.n, options.points, options.degree)
    if not options.window > 0.0:
        raise cli.CommandError(f'--window {options.window}: must be positive (s)')


def locally(params, bags, options, jobs, progress):
    """Return the BagResult of every bag, in bag order, from ``jobs`` local processes."""
    from tqdm import tqdm
    bar = tqdm(total=len(bags), desc='bags', unit='bag', disable=not progress or len(bags) < 2)
    try:
        if jobs == 1 or len(bags) == 1:
            results = []
            for bag in bags:
                results.append(fit.reduce_bag(params, bag, options, progress))
                bar.update()
            return results
        context = multiprocessing.get_context('spawn')
        with ProcessPoolExecutor(max_workers=min(jobs, len(bags)), mp_context=context) as pool:
            futures = [pool.submit(fit.reduce_bag, params, bag, options) for bag in bags]
            for future in futures:
                future.add_done_callback(lambda _: bar.update())
            return [future.result() for future in futures]
    finally:
        bar.close()


def on_cluster(params, bags, options, address, progress):
    """Return the BagResult of every bag, in bag order, from the Dask cluster at ``address``."""
    client = corpus.dask_client(address)
    try:
        run = uuid.uuid4().hex[:8]
        futures = [client.submit(fit.reduce_bag, params, bag, options, key=f'{PROG}-{run}-{k}',
                                 pure=False) for k, bag in enumerate(bags)]
        if progress:
            from distributed import progress as dask_progress
            dask_progress(futures)
        results = []
        for bag, future in zip(bags, futures):
            try:
                results.append(future.result())
            except Exception as error:   # KilledWorker, a worker that cannot import us, ...
                results.append(fit.BagResult(bag, None, None, None, 0,
                                             f'{bag}: the cluster failed its task '
                                             f'({type(error).__name__}: {error})'))
        return results
    finally:
        client.close()


def report(result, config, options):
    """Print what was fitted and how well it predicts the held-out samples."""
    table, heldout = result.table, result.heldout
    shape = ' x '.join(str(len(a)) for a in table.axes)
    estimated = int(table.estimated.sum())
    print(f'{PROG}: {result.bags} bag(s), {result.samples} samples; {estimated} of '
          f'{table.estimated.size} grid points estimated ({shape} over +-{options.extent:g}), '
          f'A in the {table.frame} frame')
    if estimated < table.estimated.size:
        print(f'{PROG}: warning: {table.estimated.size - estimated} grid points have no estimate'
              ' (too few samples near them, or rates that do not excite every joint): their '
              "samples are 0 and A there is the nearest estimated point's, not a measurement",
              file=sys.stderr)
    if heldout.samples == 0:
        print(f'{PROG}: warning: no held-out sample fell where the training blocks have an '
              'estimate: record longer for a held-out figure', file=sys.stderr)
        return
    units = ('m/s', 'm/s', 'rad/s')
    relative = ', '.join(f'{name} {e / x if x > 0 else float("inf"):.3f}' for name, e, x in
                         zip(fit.COMPONENTS, heldout.rms_error, heldout.rms_xi))
    absolute = ', '.join(f'{e:.4g} {unit}' for e, unit in zip(heldout.rms_error, units))
    print(f'{PROG}: held out ({heldout.samples} samples, every {fit.HOLD_OUT_EVERY}th '
          f'{options.block:g} s block, predicted by the fit without them): RMS error / RMS xi: '
          f'{relative} (RMS error {absolute}; the measured xi carries its noise)')


def written(path, result, config, options):
    """Write the table under a temporary name beside ``path``, then rename it."""
    path = Path(path)
    partial = path.with_name(f'.{path.name}.partial-{uuid.uuid4().hex[:8]}')
    try:
        fit.save(partial, result, config, options)
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)


main = cli.Tool(PROG, FitVerb.summary + ' Writes the table physics.model table loads.',
                [FitVerb()])


if __name__ == '__main__':
    sys.exit(main())

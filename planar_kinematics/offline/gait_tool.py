"""
planar_kinematics_gait: a chain's net displacement per gait cycle and its cost, any physics model.

Integrates the reconstruction equation g_dot = g xi_beta, xi_beta = -A_beta(r) r_dot
(:mod:`planar_kinematics.locomotion.swim`, the same core as the node's ``twist.source:
connection``) over cycles of a gait from :mod:`planar_kinematics.locomotion.gait`::

    planar_kinematics_gait --params config/swimmer_viscous.yaml --gait serpenoid
        --amplitude 0.8 --phase 1.5708 --cycles 2 --output swim.png
    planar_kinematics_gait --params config/swimmer_viscous.yaml --gait ellipse --axes 0.8 0.5
    planar_kinematics_gait --params config/floating_three_link.yaml --offset 0.5 0.3
    planar_kinematics_gait --params config/swimmer_viscous.yaml --gait-file gait.yaml

The cost is the physics model's (:data:`~planar_kinematics.locomotion.swim.COSTS`): the
dissipated energy (viscous, with the mean power), the metric length
int sqrt(r_dot^T M_r r_dot) dt (floating, perfect_fluid), none (wheeled).

``optimize`` finds a Fourier-series gait (:mod:`planar_kinematics.locomotion.optimize`)
on any physics model and writes its gait file; it prints the rotation per cycle, the
metric of the cost, the mean power (a power metric) and the loop's winding and
self-crossings, and warns in one line about each constraint the result breaks (one
simple loop, ``--max-power``, ``--max-length``)::

    planar_kinematics_gait optimize --params config/swimmer_viscous.yaml
        --objective efficiency --direction x --harmonics 4 --out gait.yaml
"""

import math
from pathlib import Path
import sys

import numpy as np
from planar_kinematics.locomotion import gait as gaits
from planar_kinematics.locomotion import optimize as optimal
from planar_kinematics.locomotion.swim import COSTS, describe_displacement, STEPS_PER_CYCLE, swim
from planar_kinematics.locomotion.table import TABLE
from planar_kinematics.offline import cli
from planar_kinematics.offline.plotting import plot_swim
from planar_kinematics.pipeline.config.parameters import config_from_file

PROG = 'planar_kinematics_gait'
MAX_SAMPLES = 10 ** 6   # cycles x steps: the arrays are held in memory at once


class SwimVerb(cli.Verb):
    """The main command: integrate a gait, print the displacement per cycle and the cost."""

    def add_arguments(self, parser):
        """Add the params file, the gait and its parameters, the integration and the plot."""
        cli.add_params(parser, text="the node's params file: chain, body frame, physics.*")
        parser.add_argument('--gait', choices=('serpenoid', 'ellipse'), default='serpenoid',
                            help='serpenoid: alpha_k = A sin(omega t + k phi); ellipse: the '
                            'first two joints trace an ellipse (default: %(default)s)')
        parser.add_argument('--gait-file', default=None, metavar='GAIT.yaml',
                            help='play a Fourier gait file (from optimize) instead of --gait, '
                            'at --frequency when given, else at its own period')
        parser.add_argument('--frequency', type=float, default=None,
                            help="Hz (default: 0.5, or the gait file's period)")
        parser.add_argument('--amplitude', type=float, default=0.8,
                            help='serpenoid: A in rad (default: %(default)s)')
        parser.add_argument('--phase', type=float, default=math.pi / 2,
                            help='serpenoid: phi in rad (default: pi/2)')
        parser.add_argument('--offset', type=float, nargs='+', default=[0.0],
                            help='serpenoid: c_k in c_k + A sin(omega t + k phi), one value for '
                            'every joint or one per joint, rad (default: 0)')
        parser.add_argument('--axes', type=float, nargs=2, default=(0.8, 0.8),
                            metavar=('A', 'B'),
                            help='ellipse: semi-axes in rad (default: 0.8 0.8)')
        parser.add_argument('--center', type=float, nargs='+', default=None,
                            help='ellipse: centre, one value per joint (default: zeros)')
        parser.add_argument('--tilt', type=float, default=0.0,
                            help='ellipse: angle of the first axis from joint 1 towards joint '
                            '2, rad (default: 0)')
        parser.add_argument('--cycles', type=int, default=1,
                            help='cycles (default: %(default)s)')
        parser.add_argument('--steps', type=int, default=STEPS_PER_CYCLE,
                            help='integration steps per cycle (default: %(default)s)')
        cli.add_output_png(parser, required=False, old=(), text='also plot the world path of '
                           'beta and the links, and the power')

    def main(self, args):
        """Swim the gait; print the displacement per cycle and the cost."""
        if args.cycles < 1 or args.steps < 8:
            raise cli.UsageError('--cycles must be >= 1 and --steps >= 8')
        if args.cycles * args.steps > MAX_SAMPLES:
            raise cli.CommandError(f'--cycles {args.cycles} x --steps {args.steps} exceeds '
                                   f'{MAX_SAMPLES} integration steps (all held in memory): '
                                   'fewer cycles or steps')
        config = cli.mobile_config(config_from_file(args.params), args.params)
        gait, described = self.gait(args, config.chain)
        try:
            result = swim(config, gait, args.cycles, args.steps)
        except MemoryError:
            raise cli.CommandError('out of memory: fewer --cycles or --steps') from None
        if args.output is not None:
            plot_swim(args.output, config, result, args.steps,
                      title=f'{Path(args.params).name}: {described}')
        print_swim(config, described, result, args.cycles)
        if args.output is not None:
            print(f'plot: {args.output}')

    @staticmethod
    def gait(args, chain):
        """Return (the gait the options name, its one-line description)."""
        frequency = 0.5 if args.frequency is None else args.frequency
        if args.gait_file is not None:
            gait = cli.gait_file_for(args.gait_file, chain.joint_names, params=args.params)
            if args.frequency is not None:
                if not 0.0 < args.frequency < math.inf:
                    raise cli.CommandError(f'--frequency {args.frequency}: must be positive '
                                           'and finite (Hz)')
                gait = gait.with_period(1.0 / args.frequency)
            return gait, gait.describe()
        if args.gait == 'serpenoid':
            gait = gaits.serpenoid(chain.joint_names, args.amplitude, frequency, args.phase,
                                   args.offset)
            offset = f', offset {list(gait.offset)} rad' if gait.offset else ''
            return gait, (f'serpenoid gait A = {gait.amplitude:g} rad, phi = '
                          f'{gait.phase:.4g} rad, f = {gait.frequency:g} Hz{offset}')
        gait = gaits.ellipse(chain.n, args.axes, args.center, args.tilt, frequency)
        return gait, gait.describe()


def print_swim(config, described, result, cycles):
    """Print the model, the displacement and rotation per cycle, and the cost."""
    length = float(np.sum(config.chain.link_lengths))
    physics = config.physics.model
    if physics.energy_output == 'power':
        model = ('drag ratio '
                 f'{", ".join(f"{k:g}" for k in sorted(set(config.physics.drag.ratio.tolist())))}')
    else:
        model = f'physics.model {physics.model}'
    print(f'{PROG}: {described}; body frame {config.body_frame.frame.kind}, {model}')
    print('net displacement per cycle (in beta at the start of the cycle):')
    for k, d in enumerate(result.displacements):
        print(f'  cycle {k + 1}: {describe_displacement(d, length)}')
    rotation = float(np.mean(result.displacements[:, 2]))
    print(f'net rotation per cycle: {rotation:+.6f} rad ({math.degrees(rotation):+.4f} deg)')
    name, unit, _ = COSTS[physics.energy_output]
    if name is None:
        print(f'cost: none (physics.model {physics.model}: '
              + ('its file has no metric)' if physics.model == TABLE
                 else 'the wheels do no work)'))
    else:
        print(f'{name} per cycle: {result.cost / cycles:.6g} {unit}')
    if physics.energy_output == 'power':
        coefficients = sorted(set(config.physics.drag.coefficient.tolist()))
        print(f'mean power: {result.mean_power:.6g} W (c = '
              f'{", ".join(f"{c:g}" for c in coefficients)} N s/m^2)')


class OptimizeVerb(cli.Verb):
    """``optimize``: the best Fourier-series gait, written as a gait file."""

    name = 'optimize'
    summary = 'find the Fourier-series gait that maximises an objective; write its gait file'
    description = ("Find the Fourier-series gait that maximises beta's displacement per "
                   'cycle, or that displacement per unit metric length, and write it as a gait '
                   'file.')

    def add_arguments(self, parser):
        """Add the params file, the objective, the basis, the range and the output."""
        cli.add_params(parser, text="the node's params file: chain, body frame, physics.*")
        parser.add_argument('--objective', choices=optimal.OBJECTIVES, default='displacement',
                            help='displacement per cycle, or efficiency: displacement over the '
                            'metric length of the cycle (default: %(default)s)')
        parser.add_argument('--direction', choices=optimal.DIRECTIONS, default='x',
                            help="beta's x, y or theta at the start of the cycle "
                            '(default: %(default)s)')
        parser.add_argument('--harmonics', type=int, default=optimal.DEFAULT_HARMONICS,
                            metavar='K', help='harmonics per joint (default: %(default)s)')
        parser.add_argument('--range', type=float, default=None, metavar='R',
                            dest='joint_range', help='|r_j| <= R rad along the cycle (default: '
                            '2 pi / 3, or with chain.description urdf the largest range within '
                            'the limits of every joint)')
        parser.add_argument('--period', type=cli.positive_seconds, default=2.0,
                            metavar='SECONDS',
                            help='the period written to the gait file (default: %(default)s)')
        parser.add_argument('--max-power', type=float, default=None, metavar='W',
                            dest='max_power', help='bound the mean power at --period (models '
                            'with a power metric: viscous, a table with a metric)')
        parser.add_argument('--max-length', type=float, default=None, metavar='L',
                            dest='max_length', help='bound the metric length per cycle (the '
                            'cost)')
        parser.add_argument('--out', required=True, metavar='GAIT.yaml',
                            help='gait file to write')

    def main(self, args):
        """Optimise; write the gait file; print the result."""
        config = cli.mobile_config(config_from_file(args.params), args.params)
        source, joint_range = '--range', args.joint_range
        if joint_range is None:
            joint_range, source = optimal.default_range(config)
        result = optimal.optimize(config, args.objective, args.direction, args.harmonics,
                                  joint_range, args.period, max_power=args.max_power,
                                  max_length=args.max_length)
        gaits.write_gait_file(args.out, result.gait, objective=result.objective,
                              direction=result.direction,
                              displacement=result.displacement, cost=result.cost,
                              efficiency=result.efficiency, params=str(args.params))
        print_optimum(config, result, args, joint_range, source)
        print(f'gait file: {args.out}')


def print_optimum(config, result, args, joint_range, source):
    """Print what was optimised, the gait's displacement, rotation, cost and loop; warn."""
    length = float(np.sum(config.chain.link_lengths))
    physics = config.physics.model
    print(f'{PROG}: optimised {result.objective} along {result.direction} '
          f'(physics.model {physics.model}): {args.harmonics} harmonics, |r_j| <= '
          f'{joint_range:.4g} rad ({source}), body frame {config.body_frame.frame.kind}')
    print(f'displacement per cycle: {describe_displacement(result.displacement, length)}')
    rotation = float(result.displacement[2])
    print(f'rotation per cycle: {rotation:+.6f} rad ({math.degrees(rotation):+.4f} deg)')
    print(f'cost (metric length per cycle, {result.metric}): {result.cost:.6g}; efficiency: '
          f'{result.efficiency:.6g} per unit cost')
    if result.mean_power is not None:
        print(f'mean power at period {args.period:g} s: {result.mean_power:.6g} W')
    print(f'loop: winds {result.loop.turning:+d} time(s), {result.loop.crossings} '
          'self-crossing(s)')
    print(f'iterations: {result.iterations} (SLSQP, tolerance {optimal.TOLERANCE:g}); '
          f'wall time: {result.seconds:.2f} s')
    warn = cli.warning(PROG)
    for line in result.warnings:
        warn(line.replace('max_power', '--max-power').replace('max_length', '--max-length'))


main = cli.Tool(PROG, 'Integrate a mobile chain over gait cycles (xi = -A(r) r_dot of its '
                'physics.model): print the net displacement and rotation per cycle and the '
                'cost (dissipated energy, metric length or none), plot the path; or, with '
                'optimize, find the best Fourier-series gait.', [SwimVerb(), OptimizeVerb()])


if __name__ == '__main__':
    sys.exit(main())

"""
A chain over gait cycles under any physics model: the reconstruction equation integrated offline.

With the local connection of ``physics.model``
(:mod:`planar_kinematics.locomotion.connection`) the body velocity follows from the
shape, xi_beta = -A_beta(r) r_dot, and the world pose of beta from the reconstruction
equation g_dot = g xi_beta (the notes' T_e L_g).  Here it is integrated over the
samples of a gait with the midpoint rule on exact SE(2) exponentials,
g_{k+1} = g_k exp(xi_beta(t_k + dt / 2) dt) (second order, and exactly a rigid
motion; :func:`planar_kinematics.core.world.integrate_path`), with the same core
the node uses.  The cost is integrated the same way:
the dissipated energy int r_dot^T M r_dot dt (viscous), the metric length
int sqrt(r_dot^T M_r r_dot) dt (floating, perfect_fluid), none (wheeled).
"""

from collections import namedtuple

import numpy as np
from planar_kinematics.core import se2, world
from planar_kinematics.core.bounds import MAX_MAGNITUDE
from planar_kinematics.locomotion.connection import (body_velocity_from_shape, CONDITION_LIMIT,
                                                     connection_in_body_frame, SingularShape,
                                                     TABLE)
from planar_kinematics.locomotion.errors import ModelError

STEPS_PER_CYCLE = 2000

# physics energy output -> (the cost's name, its unit, the unit of its rate).
COSTS = {'power': ('dissipated energy', 'J', 'W'),
         'kinetic_energy': ('metric length', 'kg^0.5 m', 'kg^0.5 m/s'),
         None: (None, None, None)}

Swim = namedtuple('Swim', ['t', 'r', 'beta', 'links', 'displacements', 'mean_power', 'power',
                           'cost', 'cost_rate', 'cost_name'], defaults=(None, None, None))
Swim.__doc__ = (
    'Gait cycles integrated: sample times ``t`` (K + 1,), shapes ``r`` (K + 1, n), world '
    'poses of beta ``beta`` (K + 1, 3) from the identity, of the medial frames of the '
    'links ``links`` (K + 1, N, 3), the net displacement of each cycle ``displacements`` '
    '(cycles, 3) as g(start)^-1 g(end) (in beta at the start of the cycle); viscous: the '
    'mean power over all cycles in W and the power at the step midpoints (K,), else None; '
    'the cost over all cycles ``cost`` (the dissipated energy in J, or the metric length '
    'int sqrt(r_dot^T M_r r_dot) dt; None for wheeled), its rate at the step midpoints '
    '``cost_rate`` (K,) and its name ``cost_name`` (from COSTS).')


def swim(config, gait, cycles=1, steps=STEPS_PER_CYCLE):
    """
    Integrate the reconstruction equation over ``cycles`` cycles of ``gait``.

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config` (chain, body
        frame, drag)
    :param gait: anything with ``frequency`` and ``joints(t) -> (r, r_dot)``, from
        :mod:`planar_kinematics.locomotion.gait`
    :param cycles: whole cycles, >= 1
    :param steps: integration steps per cycle
    :return: :class:`Swim`
    :raises ModelError: for a fixed chain, or a shape the body frame cannot take
    """
    with np.errstate(all='ignore'):   # overflow is checked on the results, by name
        return _swim(config, gait, cycles, steps)


def _checked(name, values, what):
    """
    Return values when every number is finite and at most MAX_MAGNITUDE, else raise.

    The bound keeps a finite but absurd result (a 1e308 m offset) out of the
    printout and the plot (matplotlib overflows on such axis ranges).

    :param values: an array, or a tuple of arrays of any shapes
    :raises ModelError: naming the quantity and what probably caused it
    """
    for value in values if isinstance(values, tuple) else (values,):
        value = np.asarray(value)
        if not np.all(np.isfinite(value)) or np.any(np.abs(value) > MAX_MAGNITUDE):
            raise ModelError(f'the {name} is not finite (or beyond +-{MAX_MAGNITUDE:g}) '
                             f'along the gait: {what}')
    return values


def _swim(config, gait, cycles, steps):
    physics = config.physics.model
    connection = config.physics.connection or physics.connection(config.chain)
    energy = physics.energy_output
    period = 1.0 / gait.frequency
    K = int(cycles) * int(steps)
    t = np.linspace(0.0, cycles * period, K + 1)
    dt = np.diff(t)
    middle = 0.5 * (t[:-1] + t[1:])
    r_mid, r_dot_mid = gait.joints(middle)
    _checked('gait', (t, r_mid, r_dot_mid), 'its shapes, rates or times (amplitude, '
             'frequency, cycles)')
    if physics.model == TABLE:
        _on_grid(connection, r_mid)
    if energy is not None:
        A, M = connection.metric(r_mid)
    elif physics.model == TABLE:
        A, M = connection.local_connection(r_mid), None
    else:
        A, M = _nonsingular(connection, r_mid), None
    A_beta = connection_in_body_frame(config.body_frame.frame, r_mid, A)
    xi = body_velocity_from_shape(A_beta, r_dot_mid)                # (K, 3)
    _checked('body velocity', xi, 'a shape outside the min_perturbation grid or the grid of '
             'physics.connection_table, or body_frame.offset, rates or drag parameters too '
             'large')
    rate = None if M is None else _checked(
        'cost', np.einsum('ki,kij,kj->k', r_dot_mid, M, r_dot_mid),
        'rates or physics parameters too large')
    if energy == 'kinetic_energy':
        rate = np.sqrt(np.maximum(rate, 0.0))   # M_r is positive definite: > -1 ulp
    beta = world.integrate_path(np.zeros(3), xi, dt)
    r, _ = gait.joints(t)
    frames = config.chain.forward_kinematics(r).g                   # relative to g_b
    beta_b = config.body_frame.frame.beta(r)                              # beta in g_b
    # World pose of g_b = beta beta_b^-1, then the links.
    g_b = se2.compose(beta, se2.inverse(beta_b))
    links = se2.compose(g_b[:, None, :], frames)
    ends = np.arange(0, K + 1, int(steps))
    displacements = se2.relative(beta[ends[1:]], beta[ends[:-1]])
    _checked('world path', (beta, links), 'body_frame.offset or link lengths too large')
    _checked('displacement', displacements, 'body_frame.offset or link lengths too large')
    cost = None if rate is None else float(_checked(
        'cost', np.sum(rate * dt), 'rates or physics parameters too large'))
    power = mean_power = None
    if energy == 'power':
        power, mean_power = rate, cost / (t[-1] - t[0])
    return Swim(t, r, beta, links, displacements, mean_power, power, cost, rate,
                COSTS[energy][0])


def _on_grid(connection, r):
    """Refuse, in one line, a gait with a shape ``(K, n)`` off a table's grid."""
    outside = np.flatnonzero(~connection.inside(r))
    if outside.size:
        shape = ', '.join(f'{x:.6g}' for x in r[outside[0]])
        raise ModelError(f'the gait leaves the grid of physics.connection_table '
                         f'({connection.describe_grid()}) at r = [{shape}]: keep its '
                         'amplitude and offset inside it')


def _nonsingular(connection, r):
    """
    Return the wheeled A at shapes ``(K, n)``, or refuse the first singular one in one line.

    :raises ModelError: naming the shape and its condition number
    """
    A, condition, det = connection.solve(r)
    bad = np.flatnonzero(~(condition <= CONDITION_LIMIT))
    if bad.size:
        k = bad[0]
        singular = SingularShape(r[k].tolist(), float(condition[k]), CONDITION_LIMIT)
        raise ModelError(f'the gait passes through a singular shape of physics.model wheeled: '
                         f'{singular}'.replace('; nothing published', ''))
    # A step across the singular set (det Omega_xi changes sign): xi grows without bound
    # there, and no step size integrates it.
    crossed = np.flatnonzero(np.sign(det[1:]) != np.sign(det[:-1]))
    if crossed.size:
        k = crossed[0]
        shapes = ' and '.join('[' + ', '.join(f'{x:.6g}' for x in r[j]) + ']' for j in (k, k + 1))
        raise ModelError('the gait crosses the singular shapes of physics.model wheeled '
                         f'between r = {shapes} (det Omega_xi changes sign: the wheels do not '
                         'fix the body velocity there); keep the loop off them, e.g. with an '
                         'offset')
    return A


def describe_displacement(d, length):
    """Return one line for a displacement (x, y, theta) per cycle and a body length."""
    distance = float(np.hypot(d[0], d[1]))
    return (f'x = {d[0]:+.5f} m, y = {d[1]:+.5f} m, theta = {d[2]:+.5f} rad '
            f'({distance:.5f} m = {distance / length:.4f} body lengths)')

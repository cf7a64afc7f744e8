"""
Optimal gaits: Fourier-series loops in shape space that maximise displacement or efficiency.

The gait is r_j(phi) = mean_j + sum_k (cos_jk cos k phi + sin_jk sin k phi), k = 1..K
(:class:`~planar_kinematics.locomotion.gait.FourierGait`), with parameters
p = [mean (n), cos (n x K, joint by joint), sin (n x K)].  Everything is per cycle and
geometric: neither displacement nor cost depends on the period.

- Displacement: the reconstruction equation g_dot = g xi_b, xi_b = -A(r) r_dot, in the
  base frame g_b, integrated over phi with the midpoint rule on exact SE(2)
  exponentials, G = prod_k exp(eta_k), eta_k = -A(r(phi_k)) r'(phi_k) dphi (second
  order, as :mod:`planar_kinematics.locomotion.swim`).  beta = g_c b(r) (c the
  model's frame: g_b, or a table's) moves by b0^-1 G b0 over a closed cycle
  (b0 = b(r(0))), so every body frame needs only b and its spatial Jacobian at
  the start: the displacement is in beta at the start of the cycle.
- Cost: the metric length sum_k sqrt(r'^T M r') dphi, M the model's metric.
- Gradients are exact for this discretisation: the analytic dA/dr and dM/dr
  (the model's ``connection.derivative``, in its frame c: beta = g_c e(r)), the
  right Jacobian of the SE(2) exponential and the adjoint for each factor:
  G^-1 dG = Ad_{G^-1} sum_k Ad_{Q_k} J_r(eta_k) d eta_k, Q_k = exp(eta_0)..exp(eta_k);
  the displacement's body perturbation is Ad_{b0^-1} (G^-1 dG + (I - Ad_{G^-1}) db0 b0^-1).
- The joint range |r_j(phi)| <= R is linear in p: imposed at CONSTRAINT_POINTS K phases
  and then at the exact maxima of the solution until the exact peak is within R
  (:func:`_solve`); should rounds run out, the gait is shrunk towards 0 to fit.
- SLSQP (scipy) from the best of a few serpenoid-like starts, stopping when the
  objective changes by less than TOLERANCE between iterations.  The reported
  displacement and cost are integrated again with REPORT_STEPS (Richardson on the
  second-order rule: error ~ 1e-10 for smooth gaits).

What is optimal is that of the STEPS discretisation (its displacement is within ~1e-3
relative of the exact cycle's): no feasible perturbation of the result improves that
objective by more than 1e-8 (the tests' local-optimality check).  SLSQP finds a local
optimum; the starts wind once round shape space, while per-cycle displacement also
rewards loops that wind several times (harmonic k traces a loop k times).  A robot runs
one simple loop per cycle: every loop is kept regular (:func:`speed_constraint`, so it
keeps the starts' winding), a wheeled one off the singular set
(:func:`singular_constraints`), within optional bounds on the mean power and the metric
length (:func:`bound_constraints`); the result's winding and self-crossings are checked
(:func:`loop_check`) and what it violates is said in one line each (:func:`violations`).
The model is any ``physics.model``: its own connection and derivative in its own frame
(``connection.derivative``), its metric, or the Euclidean one for a model without one.
"""

from collections import namedtuple
import math
import time

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion.curvature import frame_in_model_frame, model_connection
from planar_kinematics.locomotion.errors import ArgumentError, NO_VALUE
from planar_kinematics.locomotion.gait import FourierGait
from scipy.optimize import minimize

OBJECTIVES = ('displacement', 'efficiency')
DIRECTIONS = ('x', 'y', 'theta')
DEFAULT_RANGE = 2.0 * math.pi / 3.0
DEFAULT_HARMONICS = 4
STEPS = 96                # integration steps per cycle inside the optimiser
CONSTRAINT_POINTS = 16    # per harmonic: phases at which |r_j| <= R is imposed
REPORT_STEPS = 2048
TOLERANCE = 1e-12         # SLSQP ftol: the objective's change at convergence
MAX_ITERATIONS = 400
EXCHANGE_ROUNDS = 6        # constraint-exchange rounds (see _solve)
MIN_SPEED = 0.25          # the loop's speed floor, in units of its rms speed
LOOP_POINTS = 512         # phases at which a result's loop is checked
MORE_STARTS = 3           # further starts tried while every solution violates a constraint
SINGULAR_MARGIN = 0.1     # a loop's least |det Omega_xi| / L (wheeled: singular_constraints)
# physics energy output -> the metric of the cost; EUCLIDEAN for a model without one.
METRICS = {'power': 'power metric', 'kinetic_energy': 'kinetic-energy metric'}
EUCLIDEAN = 'Euclidean shape-space metric (the model has none)'

Cycle = namedtuple('Cycle', ['displacement', 'cost', 'd_displacement', 'd_cost', 'action',
                             'd_action'], defaults=(None, None))
Cycle.__doc__ = ('One cycle of a Fourier gait: displacement (x, y, theta) of beta in beta at '
                 'the start, the metric length, their gradients (3, P) and (P,) in p, and '
                 "the action int r'^T M r' dphi with its gradient (the mean power is "
                 '2 pi / period^2 times it).')

Result = namedtuple('Result', ['gait', 'objective', 'direction', 'displacement', 'cost',
                               'efficiency', 'value', 'iterations', 'seconds', 'message',
                               'metric', 'mean_power', 'loop', 'warnings'],
                    defaults=(None, None, None, ()))
Result.__doc__ = ('An optimised gait: the FourierGait, what was maximised, the displacement '
                  'per cycle (3,), its cost and efficiency (REPORT_STEPS), the objective value '
                  'the optimiser reached, its iterations, wall time and exit message; the '
                  'metric the cost is measured in, the mean power at the period (W; models '
                  'with a power metric, else None), the :class:`Loop` check and the '
                  'one-line warnings about the constraints it violates.')


class Basis:
    """The Fourier basis of n joints and K harmonics: r(phi) = B(phi) p."""

    def __init__(self, n, harmonics):
        """Build it for n joints and K >= 1 harmonics."""
        self.n, self.K = n, harmonics
        self.size = n * (1 + 2 * harmonics)

    def matrices(self, phi):
        """
        Return B(phi) and B'(phi) = dB / dphi, each ``(len(phi), n, P)``.

        :param phi: phases ``(M,)``
        """
        n, K = self.n, self.K
        phi = np.asarray(phi, dtype=float)
        k = np.arange(1, K + 1)
        c, s = np.cos(phi[:, None] * k), np.sin(phi[:, None] * k)     # (M, K)
        B = np.zeros((len(phi), n, self.size))
        B_prime = np.zeros_like(B)
        for j in range(n):
            B[:, j, j] = 1.0
            cos_at, sin_at = n + j * K, n + n * K + j * K
            B[:, j, cos_at:cos_at + K] = c
            B[:, j, sin_at:sin_at + K] = s
            B_prime[:, j, cos_at:cos_at + K] = -k * s
            B_prime[:, j, sin_at:sin_at + K] = k * c
        return B, B_prime

    def gait(self, p, joint_names, period=1.0):
        """Return the :class:`FourierGait` of parameters p."""
        n, K = self.n, self.K
        p = np.asarray(p, dtype=float)
        return FourierGait(tuple(joint_names), float(period), p[:n].copy(),
                           p[n:n + n * K].reshape(n, K).copy(),
                           p[n + n * K:].reshape(n, K).copy())

    def parameters(self, gait):
        """Return p of a :class:`FourierGait` with this basis's n and K."""
        return np.concatenate([gait.mean, gait.cos.ravel(), gait.sin.ravel()])


def right_jacobian(eta):
    """
    Return J_r(eta) ``(..., 3, 3)``: d exp(eta + e) = exp(eta) hat(J_r(eta) e) to first order.

    :param eta: twists ``(..., 3)`` (v_x, v_y, omega)
    """
    eta = np.asarray(eta, dtype=float)
    x, y, w = eta[..., 0], eta[..., 1], eta[..., 2]
    small = np.abs(w) < 1e-4
    w_safe = np.where(small, 1.0, w)
    w2 = w * w
    sinc = np.where(small, 1.0 - w2 / 6.0, np.sin(w_safe) / w_safe)
    cosc = np.where(small, w / 2.0 - w * w2 / 24.0, (1.0 - np.cos(w_safe)) / w_safe)
    # (w - sin w) / w^2 and (1 - cos w) / w^2
    a = np.where(small, w / 6.0 - w * w2 / 120.0, (w_safe - np.sin(w_safe)) / w_safe ** 2)
    b = np.where(small, 0.5 - w2 / 24.0, (1.0 - np.cos(w_safe)) / w_safe ** 2)
    J = np.zeros(eta.shape[:-1] + (3, 3))
    J[..., 0, 0], J[..., 0, 1] = sinc, cosc
    J[..., 1, 0], J[..., 1, 1] = -cosc, sinc
    J[..., 0, 2] = x * a - y * b
    J[..., 1, 2] = x * b + y * a
    J[..., 2, 2] = 1.0
    return J


def _prefix_products(E):
    """Return Q_k = E_0 E_1 .. E_k ``(M, 3)`` of poses ``(M, 3)``, in plain floats."""
    Q = np.empty_like(E)
    x = y = theta = 0.0
    c, s = 1.0, 0.0
    for k, (dx, dy, dtheta) in enumerate(E.tolist()):
        x, y = x + c * dx - s * dy, y + s * dx + c * dy
        theta += dtheta
        c, s = math.cos(theta), math.sin(theta)
        Q[k] = x, y, theta
    return Q


class Problem:
    """A chain, its model and body frame, and a Fourier basis: the cycle and its gradient."""

    def __init__(self, config, harmonics=DEFAULT_HARMONICS, steps=STEPS):
        """
        Prepare the tables for a mobile chain.

        The model's own connection and derivative
        (:func:`~planar_kinematics.locomotion.curvature.model_connection`), in its frame;
        the cost in its metric, or, for a model without one (wheeled, a table without a
        metric), the Euclidean length of the loop in shape space.

        :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
        :raises ValueError: for a fixed chain
        """
        self.config = config
        self.connection = model_connection(config)
        physics = config.physics.model
        self.metric = METRICS.get(physics.energy_output, EUCLIDEAN)
        self.basis = Basis(config.chain.n, harmonics)
        self.steps = steps
        self._tables = {}

    def derivative(self, r):
        """Return the model's Derivative at shapes r ``(M, n)``, with a metric (else Euclidean)."""
        d = self.connection.derivative(r, metric=True)
        if d.M is not None:
            return d
        n = r.shape[-1]
        M = np.broadcast_to(np.eye(n), r.shape[:-1] + (n, n))
        return d._replace(M=M, dM=np.zeros(r.shape[:-1] + (n, n, n)))

    def _samples(self, steps):
        if steps not in self._tables:
            phi = 2.0 * math.pi * (np.arange(steps) + 0.5) / steps
            self._tables[steps] = self.basis.matrices(phi)
        return self._tables[steps]

    def cycle(self, p, steps=None, gradient=True):
        """
        Return the :class:`Cycle` of parameters p (gradients None without gradient).

        :param steps: integration steps (default: the problem's)
        """
        steps = self.steps if steps is None else steps
        B, B_prime = self._samples(steps)
        dphi = 2.0 * math.pi / steps
        p = np.asarray(p, dtype=float)
        r, r_prime = B @ p, B_prime @ p                                    # (M, n)
        A, dA, M, dM = self.derivative(r)                                 # in the model's frame
        eta = -(A @ r_prime[:, :, None])[:, :, 0] * dphi                   # (M, 3)
        Q = _prefix_products(se2.exp(eta))
        G = Q[-1]
        B0, _ = self.basis.matrices(np.zeros(1))
        # beta relative to the model's frame c at the start: beta moves by b0^-1 G b0.
        b0, S0 = frame_in_model_frame(self.config.body_frame.frame, self.connection.frame,
                                      B0[0] @ p)
        displacement = se2.compose(se2.inverse(b0), se2.compose(G, b0))
        q = np.einsum('ki,kij,kj->k', r_prime, M, r_prime)
        speed = np.sqrt(np.maximum(q, 0.0))
        cost = float(np.sum(speed) * dphi)
        action = float(np.sum(q) * dphi)
        if not gradient:
            return Cycle(displacement, cost, None, None, action)
        d_eta = -dphi * (np.einsum('kjal,kl,kjp->kap', dA, r_prime, B)
                         + A @ B_prime)                                    # (M, 3, P)
        Ad_G_inv = se2.Ad_inv(G)
        psi = Ad_G_inv @ np.einsum('kab,kbp->ap', se2.Ad(Q) @ right_jacobian(eta), d_eta)
        sigma = S0 @ B0[0]                                                 # (3, P)
        body = se2.Ad_inv(b0) @ (psi + (np.eye(3) - Ad_G_inv) @ sigma)
        c, s = math.cos(displacement[2]), math.sin(displacement[2])
        d_displacement = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ body
        dq = (2.0 * np.einsum('ki,kij,kjp->kp', r_prime, M, B_prime)
              + np.einsum('ka,kjab,kb,kjp->kp', r_prime, dM, r_prime, B))
        weight = np.divide(0.5 * dphi, speed, out=np.zeros_like(speed), where=speed > 0.0)
        return Cycle(displacement, cost, d_displacement, weight @ dq, action,
                     dphi * dq.sum(axis=0))

    def report(self, p):
        """Return (displacement, cost) integrated finely (Richardson on REPORT_STEPS)."""
        fine = self.cycle(p, REPORT_STEPS, gradient=False)
        coarse = self.cycle(p, REPORT_STEPS // 2, gradient=False)
        return ((4.0 * fine.displacement - coarse.displacement) / 3.0,
                (4.0 * fine.cost - coarse.cost) / 3.0)


def objective_value(cycle, objective, direction, gradient=True):
    """
    Return the objective (and its gradient) of a :class:`Cycle`: displacement or efficiency.

    :param direction: 'x', 'y' or 'theta'
    """
    a = DIRECTIONS.index(direction)
    d = cycle.displacement[a]
    if objective == 'displacement':
        return (d, cycle.d_displacement[a]) if gradient else d
    cost = cycle.cost
    value = d / cost if cost > 0.0 else 0.0
    if not gradient:
        return value
    if cost <= 0.0:
        return value, np.zeros_like(cycle.d_cost)
    return value, cycle.d_displacement[a] / cost - d * cycle.d_cost / cost ** 2


def default_range(config):
    """
    Return the default joint range R and where it comes from: the URDF's limits, or 2 pi / 3.

    With ``chain.description: urdf`` the largest symmetric range inside every
    joint's limits (min over the limited joints of min(-lower, upper)), capped at
    pi; a joint whose limits exclude the straight shape (0) is refused.

    :return: (R, a few words naming the source)
    """
    pairs = zip(config.chain.joint_names, config.description.joint_limits)
    limited = [(name, limits) for name, limits in pairs if limits is not None]
    if not limited:
        return DEFAULT_RANGE, 'default 2 pi / 3'
    for name, (lower, upper) in limited:
        if not lower < 0.0 < upper:
            raise ArgumentError('joint_range', NO_VALUE, f'joint {name!r}: URDF limits '
                                f'[{lower:g}, {upper:g}] exclude the straight shape 0, which '
                                'every gait loop here is centred near: give {name}')
    R = min(min(-lower, upper) for _, (lower, upper) in limited)
    return min(R, math.pi), 'the URDF joint limits'


def range_constraint(basis, joint_range, phi):
    """Return (C, bound): |r_j(phi_m)| <= R for every joint and phase as C p <= bound."""
    B, _ = basis.matrices(np.asarray(phi, dtype=float))
    B = B.reshape(-1, basis.size)
    return np.concatenate([B, -B]), np.full(2 * len(B), joint_range)


def peak_phases(basis, p):
    """
    Return (peak, phases): max_phi max_j |r_j(phi)| and the phases of each joint's maxima.

    The maxima of every joint on a grid of 32 K phases, refined by Newton's method on
    r_j'(phi) = 0 (the series' own derivatives), so the peak is exact to rounding.
    """
    n, K = basis.n, basis.K
    p = np.asarray(p, dtype=float)
    k = np.arange(1, K + 1)
    mean, cos, sin = p[:n], p[n:n + n * K].reshape(n, K), p[n + n * K:].reshape(n, K)

    def series(phi, j):
        c, s = np.cos(np.multiply.outer(phi, k)), np.sin(np.multiply.outer(phi, k))
        return (mean[j] + c @ cos[j] + s @ sin[j], s @ (-k * cos[j]) + c @ (k * sin[j]),
                -(c @ (k * k * cos[j]) + s @ (k * k * sin[j])))

    grid = 2.0 * math.pi * np.arange(32 * K) / (32 * K)
    top, phases = 0.0, []
    for j in range(n):
        r = np.abs(series(grid, j)[0])
        local = np.flatnonzero((r >= np.roll(r, 1)) & (r >= np.roll(r, -1)))
        phi = grid[local]
        for _ in range(6):
            _, first, second = series(phi, j)
            step = np.divide(first, second, out=np.zeros_like(first), where=second != 0.0)
            phi = phi - np.clip(step, -grid[1], grid[1])
        values = np.abs(series(phi, j)[0])
        top = max(top, float(values.max()), float(r.max()))
        phases.extend(phi.tolist())
    return top, np.mod(phases, 2.0 * math.pi)


def peak(basis, p):
    """Return max_phi max_j |r_j(phi)|, exact to rounding (:func:`peak_phases`)."""
    return peak_phases(basis, p)[0]


def within_range(basis, p, joint_range):
    """Return p shrunk towards zero, if needed, so that the peak is <= joint_range."""
    top = peak(basis, p)
    return p * (joint_range / top) if top > joint_range else p


def starts(basis, joint_range):
    """
    Return starting parameter vectors: travelling waves r_j = a cos(phi - s j psi) about means.

    For two joints these are circles, both ways round; means on the diagonals give the
    rotation gaits their off-centre loops.
    """
    n, K = basis.n, basis.K
    candidates = []
    offsets = [np.zeros(n)]
    for signs in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        mean = np.zeros(n)
        mean[0], mean[min(1, n - 1)] = signs[0], signs[1]
        offsets.append(mean * joint_range / 3.0)
    for mean in offsets:
        amplitude = joint_range / 2.0 if not mean.any() else joint_range / 3.0
        for psi in (math.pi / 2.0, math.pi / 3.0, 2.0 * math.pi / 3.0):
            for s in (1.0, -1.0):
                p = np.zeros(basis.size)
                p[:n] = mean
                for j in range(n):
                    # a cos(phi - s j psi) = a cos(s j psi) cos phi + a sin(s j psi) sin phi
                    p[n + j * K] = amplitude * math.cos(s * j * psi)
                    p[n + n * K + j * K] = amplitude * math.sin(s * j * psi)
                candidates.append(p)
    return candidates


def check_tabulated(config, extent, name='joint_range'):
    """
    Refuse shapes beyond a min_perturbation frame's table: beta is tabulated only on it.

    :param name: the caller's name of ``extent``, for the message
    :raises ArgumentError: naming ``name`` and body_frame.min_perturbation.range
    """
    table = getattr(config.body_frame.frame, 'table', None)
    if table is not None and extent > table.extent * (1.0 + 1e-12):
        raise ArgumentError(name, float(extent), 'beyond body_frame.min_perturbation.range '
                            f'{table.extent:g}, where the min_perturbation frame is tabulated '
                            '(a smaller {name} or a larger table)')


Loop = namedtuple('Loop', ['turning', 'crossings'])
Loop.__doc__ = ('A gait loop as a robot runs it: the turning number of its tangent (+1 or '
                '-1 for one simple loop per cycle, k for a loop that winds k times) and the '
                'number of its self-crossings, in its plane (the two joints, or the plane of '
                "the two principal axes of a longer chain's loop).")


def loop_check(basis, p, points=LOOP_POINTS):
    """
    Return the :class:`Loop` of parameters p, sampled at ``points`` phases.

    The turning number sums the tangent's turns between samples (each wrapped to
    (-pi, pi]); crossings are the pairs of non-adjacent chords of the sampled
    polygon that cross.
    """
    phi = 2.0 * math.pi * (np.arange(points) + 0.5) / points
    B, B_prime = basis.matrices(phi)
    r, r_prime = B @ p, B_prime @ p                                        # (M, n)
    if basis.n > 2:     # the plane of the loop's two principal axes
        plane = np.linalg.svd(r - r.mean(axis=0), full_matrices=False)[2][:2].T
        r, r_prime = r @ plane, r_prime @ plane
    angle = np.arctan2(r_prime[:, 1], r_prime[:, 0])
    turns = np.angle(np.exp(1j * (np.roll(angle, -1) - angle)))
    turning = int(round(float(turns.sum()) / (2.0 * math.pi)))
    a, b = r, np.roll(r, -1, axis=0)                                       # chords a_k -> b_k

    def side(p, q, x):                                                     # orientation of pqx
        return ((q[..., 0] - p[..., 0]) * (x[..., 1] - p[..., 1])
                - (q[..., 1] - p[..., 1]) * (x[..., 0] - p[..., 0]))

    i, j = np.triu_indices(points, 2)
    keep = (j - i) % points != points - 1                                  # not adjacent
    i, j = i[keep], j[keep]
    crosses = ((side(a[i], b[i], a[j]) * side(a[i], b[i], b[j]) < 0.0)
               & (side(a[j], b[j], a[i]) * side(a[j], b[j], b[i]) < 0.0))
    return Loop(turning, int(crosses.sum()))


def speed_constraint(basis):
    """
    Return the SLSQP constraint |r'(phi_k)|^2 >= MIN_SPEED^2 mean_k |r'(phi_k)|^2.

    A loop whose speed never vanishes keeps its turning number along the optimiser's
    path (a regular homotopy: Whitney-Graustein), so the once-winding starts stay
    once-winding; :func:`loop_check` checks the result.
    """
    phi = 2.0 * math.pi * np.arange(CONSTRAINT_POINTS * basis.K) / (CONSTRAINT_POINTS
                                                                    * basis.K)
    _, B_prime = basis.matrices(phi)                                       # (M, n, P)

    def value(p):
        q = np.sum((B_prime @ p) ** 2, axis=-1)
        return q - MIN_SPEED ** 2 * q.mean()

    def jacobian(p):
        dq = 2.0 * np.einsum('kn,knp->kp', B_prime @ p, B_prime)
        return dq - MIN_SPEED ** 2 * dq.mean(axis=0)

    return {'type': 'ineq', 'fun': value, 'jac': jacobian}


def bound_constraints(problem, max_power=None, max_length=None, period=2.0):
    """
    Return the SLSQP constraints of the bounds given: mean power (W) and metric length.

    The mean power at the period is 2 pi / period^2 int r'^T M r' dphi (the power
    metric); the length is the cost, the metric length per cycle.

    :raises ArgumentError: naming max_power for a model without a power metric
    """
    constraints, last = [], {}

    def cycle(p):
        key = p.tobytes()
        if key not in last:
            last.clear()
            last[key] = problem.cycle(p)
        return last[key]

    if max_power is not None:
        physics = problem.config.physics.model
        if physics.energy_output != 'power':
            raise ArgumentError('max_power', max_power, f'physics.model {physics.model} has '
                                'no power metric: bound the metric length instead')
        scale = 2.0 * math.pi / period ** 2
        constraints.append({'type': 'ineq', 'fun': lambda p: max_power - scale * cycle(
            p).action, 'jac': lambda p: -scale * cycle(p).d_action})
    if max_length is not None:
        constraints.append({'type': 'ineq', 'fun': lambda p: max_length - cycle(p).cost,
                            'jac': lambda p: -cycle(p).d_cost})
    return constraints


def singular_constraints(problem, p0):
    """
    Return the SLSQP constraint that keeps a loop off the model's singular set, if it has one.

    A model with a ``singular_margin`` (wheeled: det Omega_xi, of one sign on each side
    of its singular shapes) keeps that sign of the start's loop, at least
    SINGULAR_MARGIN, at the constraint phases: near the singular set the
    displacement per cycle grows without bound, and no robot follows it there.
    """
    margin = getattr(problem.connection, 'singular_margin', None)
    if margin is None:
        return []
    basis = problem.basis
    phi = 2.0 * math.pi * np.arange(CONSTRAINT_POINTS * basis.K) / (CONSTRAINT_POINTS
                                                                    * basis.K)
    B, _ = basis.matrices(phi)
    sign = 1.0 if np.median(margin(B @ p0)[0]) >= 0.0 else -1.0

    def value(p):
        return sign * margin(B @ p)[0] - SINGULAR_MARGIN

    def jacobian(p):
        return sign * np.einsum('kn,knp->kp', margin(B @ p)[1], B)

    return [{'type': 'ineq', 'fun': value, 'jac': jacobian}]


def violations(result_loop, mean_power, cost, max_power=None, max_length=None):
    """Return one line per constraint the result violates (loop, power, length)."""
    lines = []
    if abs(result_loop.turning) != 1 or result_loop.crossings:
        lines.append(f'the gait loop is not one simple loop per cycle: it winds '
                     f'{result_loop.turning} time(s) and crosses itself '
                     f'{result_loop.crossings} time(s); a robot runs it as a knot')
    if max_power is not None and mean_power > max_power * (1.0 + 1e-6):
        lines.append(f'mean power {mean_power:.6g} W exceeds max_power {max_power:g} W')
    if max_length is not None and cost > max_length * (1.0 + 1e-6):
        lines.append(f'metric length {cost:.6g} exceeds max_length {max_length:g}')
    return lines


def _solve(negative, p0, basis, joint_range, extra=()):
    """
    Return (SLSQP's solution, iterations) under |r_j(phi)| <= R at every phase.

    The constraint is imposed at CONSTRAINT_POINTS K phases, then, until the exact
    peak (:func:`peak_phases`) is within the range, also at the phases of the
    maxima of the last solution (an exchange method; it ends in two or three rounds).

    :param extra: further SLSQP constraints (the loop's speed, the bounds)
    """
    phi = 2.0 * math.pi * np.arange(CONSTRAINT_POINTS * basis.K) / (CONSTRAINT_POINTS
                                                                    * basis.K)
    p, iterations = p0, 0
    for _ in range(EXCHANGE_ROUNDS):
        C, bound = range_constraint(basis, joint_range, phi)
        solution = minimize(negative, p, jac=True, method='SLSQP', constraints=[
            {'type': 'ineq', 'fun': lambda p: bound - C @ p, 'jac': lambda p: -C}, *extra],
            options={'ftol': TOLERANCE, 'maxiter': MAX_ITERATIONS})
        iterations += int(solution.nit)
        p = solution.x
        top, phases = peak_phases(basis, p)
        if top <= joint_range * (1.0 + 1e-12):
            break
        phi = np.concatenate([phi, phases])
    return solution, iterations


def _check_arguments(objective, direction, harmonics, joint_range, max_power, max_length):
    """Refuse a bad argument in one line naming it."""
    if objective not in OBJECTIVES:
        raise ArgumentError('objective', objective, f'must be one of {", ".join(OBJECTIVES)}')
    if direction not in DIRECTIONS:
        raise ArgumentError('direction', direction, f'must be one of {", ".join(DIRECTIONS)}')
    if not isinstance(harmonics, int) or not 1 <= harmonics <= 32:
        raise ArgumentError('harmonics', harmonics, 'must be an integer in 1..32')
    if not (isinstance(joint_range, (int, float)) and 0.0 < joint_range <= math.pi):
        raise ArgumentError('joint_range', joint_range, 'must be in (0, pi] rad')
    for name, value in (('max_power', max_power), ('max_length', max_length)):
        if value is not None and not (isinstance(value, (int, float)) and 0.0 < value < math.inf):
            raise ArgumentError(name, value, 'must be positive and finite')


def _finite_value(problem, p, objective, direction):
    """Return the objective of p without gradient, -inf where it is not finite."""
    with np.errstate(all='ignore'):
        value = objective_value(problem.cycle(p, gradient=False), objective, direction,
                                gradient=False)
    return value if math.isfinite(value) else -math.inf


@single_threaded_blas
def optimize(config, objective='displacement', direction='x', harmonics=DEFAULT_HARMONICS,
             joint_range=DEFAULT_RANGE, period=2.0, joint_names=None, keep=2, max_power=None,
             max_length=None):
    """
    Return the :class:`Result` of maximising the objective over Fourier gaits.

    Every loop is kept regular (:func:`speed_constraint`), and of the solutions from
    the ``keep`` best starts the best that is one simple loop within the bounds wins;
    while none is, up to MORE_STARTS further starts are tried, and if none is then,
    the best, with warnings (:attr:`Result.warnings`).

    :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config` of a mobile chain
    :param objective: 'displacement' (beta's displacement per cycle along direction) or
        'efficiency' (that displacement over the cycle's metric length)
    :param direction: 'x', 'y' or 'theta'
    :param harmonics: K >= 1 per joint
    :param joint_range: R > 0: |r_j| <= R along the cycle
    :param period: written to the gait (s); the optimum does not depend on it, but for
        max_power
    :param max_power: a bound on the mean power at the period (W), or None
    :param max_length: a bound on the metric length per cycle (the cost), or None
    :raises ArgumentError: naming the offending argument
    """
    _check_arguments(objective, direction, harmonics, joint_range, max_power, max_length)
    check_tabulated(config, joint_range)
    started = time.perf_counter()
    problem = Problem(config, harmonics)
    basis = problem.basis

    def negative(p):
        value, grad = objective_value(problem.cycle(p), objective, direction)
        return -value, -grad

    extra = [speed_constraint(basis), *bound_constraints(problem, max_power, max_length,
                                                         period)]
    ranked = sorted(starts(basis, joint_range),
                    key=lambda p: -_finite_value(problem, p, objective, direction))
    candidates, iterations = [], 0
    for k, p0 in enumerate(ranked[:keep + MORE_STARTS]):
        if k >= keep and any(not c[3] for c in candidates):
            break      # beyond keep only while every solution so far violates something
        solution, spent = _solve(negative, p0, basis, joint_range,
                                 extra + singular_constraints(problem, p0))
        iterations += spent
        candidates.append(_candidate(problem, solution, joint_range, period, max_power,
                                     max_length))
    ok = [c for c in candidates if not c[3]] or candidates
    best, p, report, warnings = max(ok, key=lambda c: -c[0].fun)
    displacement, cost, mean_power, loop = report
    a = DIRECTIONS.index(direction)
    names = config.chain.joint_names if joint_names is None else joint_names
    return Result(gait=basis.gait(p, names, period), objective=objective,
                  direction=direction, displacement=displacement, cost=float(cost),
                  efficiency=float(displacement[a] / cost) if cost > 0.0 else 0.0,
                  value=-float(best.fun), iterations=iterations,
                  seconds=time.perf_counter() - started, message=str(best.message),
                  metric=problem.metric, mean_power=mean_power, loop=loop,
                  warnings=tuple(warnings))


def _candidate(problem, solution, joint_range, period, max_power, max_length):
    """Return (solution, p within range, (displacement, cost, mean power, loop), warnings)."""
    p = within_range(problem.basis, solution.x, joint_range)
    displacement, cost = problem.report(p)
    if not (np.all(np.isfinite(displacement)) and math.isfinite(cost)):
        raise ArgumentError('joint_range', joint_range, "the optimised gait's displacement or "
                            'cost is not finite: the model or body frame is not defined along '
                            'it (a smaller {name})')
    physics = problem.config.physics.model
    mean_power = None
    if physics.energy_output == 'power':
        fine = problem.cycle(p, REPORT_STEPS, gradient=False)
        mean_power = 2.0 * math.pi / period ** 2 * fine.action
    loop = loop_check(problem.basis, p)
    return solution, p, (displacement, cost, mean_power, loop), violations(
        loop, mean_power, cost, max_power, max_length)

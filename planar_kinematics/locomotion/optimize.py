"""
Optimal gaits: Fourier-series loops in shape space that maximise displacement or efficiency.

The gait is r_j(phi) = mean_j + sum_k (cos_jk cos k phi + sin_jk sin k phi), k = 1..K
(:class:`~planar_kinematics.locomotion.gait.FourierGait`), with parameters
p = [mean (n), cos (n x K, joint by joint), sin (n x K)].  Everything is per cycle and
geometric: neither displacement nor cost depends on the period.

- Displacement: the reconstruction equation g_dot = g xi_b, xi_b = -A(r) r_dot, in the
  base frame g_b, integrated over phi with the midpoint rule on exact SE(2)
  exponentials, G = prod_k exp(eta_k), eta_k = -A(r(phi_k)) r'(phi_k) dphi (second
  order, as :mod:`planar_kinematics.locomotion.swim`).  beta = g_b b(r) moves by
  b0^-1 G b0 over a closed cycle (b0 = b(r(0))), so every body frame needs only b
  and its spatial Jacobian at the start: the displacement is in beta at the start
  of the cycle.
- Cost: the metric length sum_k sqrt(r'^T M r') dphi, M the model's metric.
- Gradients are exact for this discretisation: the analytic dA/dr and dM/dr
  (:func:`~planar_kinematics.locomotion.curvature.connection_derivative`), the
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
rewards loops that wind several times (harmonic k traces a loop k times), which the
optimiser reaches only from nearby starts.
"""

from collections import namedtuple
import math
import time

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion.curvature import connection_derivative, link_tensors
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

Cycle = namedtuple('Cycle', ['displacement', 'cost', 'd_displacement', 'd_cost'])
Cycle.__doc__ = ('One cycle of a Fourier gait: displacement (x, y, theta) of beta in beta at '
                 'the start, the metric length, and their gradients (3, P) and (P,) in p.')

Result = namedtuple('Result', ['gait', 'objective', 'direction', 'displacement', 'cost',
                               'efficiency', 'value', 'iterations', 'seconds', 'message'])
Result.__doc__ = ('An optimised gait: the FourierGait, what was maximised, the displacement '
                  'per cycle (3,), its cost and efficiency (REPORT_STEPS), the objective value '
                  'the optimiser reached, its iterations, wall time and exit message.')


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

        :param config: :class:`~planar_kinematics.pipeline.parameters.Config`
        :raises ValueError: for a fixed chain
        """
        self.config = config
        self.D = link_tensors(config)
        self.basis = Basis(config.chain.n, harmonics)
        self.steps = steps
        self._tables = {}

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
        A, dA, M, dM = connection_derivative(self.config.chain, self.D, r, metric=True)
        eta = -(A @ r_prime[:, :, None])[:, :, 0] * dphi                   # (M, 3)
        Q = _prefix_products(se2.exp(eta))
        G = Q[-1]
        B0, _ = self.basis.matrices(np.zeros(1))
        b0, S0 = self.config.body_frame.spatial_jacobian(B0[0] @ p)
        displacement = se2.compose(se2.inverse(b0), se2.compose(G, b0))
        q = np.einsum('ki,kij,kj->k', r_prime, M, r_prime)
        speed = np.sqrt(np.maximum(q, 0.0))
        cost = float(np.sum(speed) * dphi)
        if not gradient:
            return Cycle(displacement, cost, None, None)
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
        return Cycle(displacement, cost, d_displacement, weight @ dq)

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
    pairs = zip(config.chain.joint_names, getattr(config, 'joint_limits', ()))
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
    table = getattr(config.body_frame, 'table', None)
    if table is not None and extent > table.extent * (1.0 + 1e-12):
        raise ArgumentError(name, float(extent), 'beyond body_frame.min_perturbation.range '
                            f'{table.extent:g}, where the min_perturbation frame is tabulated '
                            '(a smaller {name} or a larger table)')


def _solve(negative, p0, basis, joint_range):
    """
    Return (SLSQP's solution, iterations) under |r_j(phi)| <= R at every phase.

    The constraint is imposed at CONSTRAINT_POINTS K phases, then, until the exact
    peak (:func:`peak_phases`) is within the range, also at the phases of the
    maxima of the last solution (an exchange method; it ends in two or three rounds).
    """
    phi = 2.0 * math.pi * np.arange(CONSTRAINT_POINTS * basis.K) / (CONSTRAINT_POINTS
                                                                    * basis.K)
    p, iterations = p0, 0
    for _ in range(EXCHANGE_ROUNDS):
        C, bound = range_constraint(basis, joint_range, phi)
        solution = minimize(negative, p, jac=True, method='SLSQP', constraints=[
            {'type': 'ineq', 'fun': lambda p: bound - C @ p, 'jac': lambda p: -C}],
            options={'ftol': TOLERANCE, 'maxiter': MAX_ITERATIONS})
        iterations += int(solution.nit)
        p = solution.x
        top, phases = peak_phases(basis, p)
        if top <= joint_range * (1.0 + 1e-12):
            break
        phi = np.concatenate([phi, phases])
    return solution, iterations


@single_threaded_blas
def optimize(config, objective='displacement', direction='x', harmonics=DEFAULT_HARMONICS,
             joint_range=DEFAULT_RANGE, period=2.0, joint_names=None, keep=2):
    """
    Return the :class:`Result` of maximising the objective over Fourier gaits.

    :param config: :class:`~planar_kinematics.pipeline.parameters.Config` of a mobile chain
    :param objective: 'displacement' (beta's displacement per cycle along direction) or
        'efficiency' (that displacement over the cycle's metric length)
    :param direction: 'x', 'y' or 'theta'
    :param harmonics: K >= 1 per joint
    :param joint_range: R > 0: |r_j| <= R along the cycle
    :param period: written to the gait (s); the optimum does not depend on it
    :raises ArgumentError: naming the offending argument
    """
    if objective not in OBJECTIVES:
        raise ArgumentError('objective', objective, f'must be one of {", ".join(OBJECTIVES)}')
    if direction not in DIRECTIONS:
        raise ArgumentError('direction', direction, f'must be one of {", ".join(DIRECTIONS)}')
    if not isinstance(harmonics, int) or not 1 <= harmonics <= 32:
        raise ArgumentError('harmonics', harmonics, 'must be an integer in 1..32')
    if not (isinstance(joint_range, (int, float)) and 0.0 < joint_range <= math.pi):
        raise ArgumentError('joint_range', joint_range, 'must be in (0, pi] rad')
    check_tabulated(config, joint_range)
    started = time.perf_counter()
    problem = Problem(config, harmonics)
    basis = problem.basis

    def negative(p):
        value, grad = objective_value(problem.cycle(p), objective, direction)
        return -value, -grad

    ranked = sorted(starts(basis, joint_range), key=lambda p: -objective_value(
        problem.cycle(p, gradient=False), objective, direction, gradient=False))
    best, iterations = None, 0
    for p0 in ranked[:keep]:
        solution, spent = _solve(negative, p0, basis, joint_range)
        iterations += spent
        if best is None or solution.fun < best.fun:
            best = solution
    p = within_range(basis, best.x, joint_range)
    value = objective_value(problem.cycle(p, gradient=False), objective, direction,
                            gradient=False)
    displacement, cost = problem.report(p)
    if not (np.all(np.isfinite(displacement)) and math.isfinite(cost)):
        raise ArgumentError('joint_range', joint_range, "the optimised gait's displacement or "
                            'cost is not finite: the model or body frame is not defined along '
                            'it (a smaller {name})')
    a = DIRECTIONS.index(direction)
    names = config.chain.joint_names if joint_names is None else joint_names
    return Result(gait=basis.gait(p, names, period), objective=objective,
                  direction=direction, displacement=displacement, cost=float(cost),
                  efficiency=float(displacement[a] / cost) if cost > 0.0 else 0.0,
                  value=float(value), iterations=iterations,
                  seconds=time.perf_counter() - started, message=str(best.message))

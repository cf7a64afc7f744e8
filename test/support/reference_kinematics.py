"""
Independent reference kinematics for the tests: plain numpy, no planar_kinematics.

Everything here works on 3x3 homogeneous matrices and is written from the
definitions (Hatton & Choset, ch. 2), not from the core's formulas, so that the
tests compare the core against something that could disagree with it:

- forward kinematics by multiplying link and joint matrices one link at a time;
- the matrix exponential by scaling and squaring a Taylor series;
- body velocities by central finite differences, g(r - eps)^-1 g(r + eps), whose
  logarithm is taken with the Mercator series (the argument is within ~1e-4 of I).

Poses are (x, y, theta), twists (v_x, v_y, omega), as in the core.
"""

import numpy as np

EPS = 1e-6


def mat(p):
    """Return homogeneous matrices ``(..., 3, 3)`` of poses ``(..., 3)``."""
    p = np.asarray(p, dtype=float)
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    M = np.zeros(p.shape[:-1] + (3, 3))
    M[..., 0, 0], M[..., 0, 1], M[..., 0, 2] = c, -s, p[..., 0]
    M[..., 1, 0], M[..., 1, 1], M[..., 1, 2] = s, c, p[..., 1]
    M[..., 2, 2] = 1.0
    return M


def xyt(M):
    """Return (x, y, theta) of homogeneous matrices, theta in (-pi, pi]."""
    return np.stack([M[..., 0, 2], M[..., 1, 2], np.arctan2(M[..., 1, 0], M[..., 0, 0])],
                    axis=-1)


def inv(M):
    """Return the inverse of homogeneous matrices by numpy's general inverse."""
    return np.linalg.inv(M)


def hat(xi):
    """Return se(2) matrices of twists ``(..., 3)``."""
    xi = np.asarray(xi, dtype=float)
    X = np.zeros(xi.shape[:-1] + (3, 3))
    X[..., 0, 1], X[..., 1, 0] = -xi[..., 2], xi[..., 2]
    X[..., 0, 2], X[..., 1, 2] = xi[..., 0], xi[..., 1]
    return X


def vee(X):
    """Return twists of se(2) matrices (the antisymmetric part for the angle)."""
    return np.stack([X[..., 0, 2], X[..., 1, 2], 0.5 * (X[..., 1, 0] - X[..., 0, 1])], axis=-1)


def expm(X, terms=20):
    """Return the matrix exponential by scaling and squaring a Taylor series."""
    X = np.asarray(X, dtype=float)
    norm = np.max(np.abs(X)) if X.size else 0.0
    squarings = max(0, int(np.ceil(np.log2(norm + 1e-300))) + 4) if norm > 0 else 0
    A = X / 2.0 ** squarings
    result = np.broadcast_to(np.eye(X.shape[-1]), X.shape).copy()
    term = result.copy()
    for k in range(1, terms):
        term = term @ A / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def log_near_identity(M, terms=8):
    """Return log M = sum (-1)^(k+1) (M - I)^k / k, valid for M within ~1e-2 of I."""
    A = M - np.eye(3)
    assert np.max(np.abs(A)) < 1e-2, 'log_near_identity used far from the identity'
    result = np.zeros_like(A)
    power = np.broadcast_to(np.eye(3), A.shape).copy()
    for k in range(1, terms):
        power = power @ A
        result = result + (-1) ** (k + 1) * power / k
    return result


def Ad_inv_of(M, xi):
    """Return Ad_M^-1 xi from its definition hat(Ad_M^-1 xi) = M^-1 hat(xi) M."""
    return vee(inv(M) @ hat(xi) @ M)


def Ad_of(M, xi):
    """Return Ad_M xi from its definition hat(Ad_M xi) = M hat(xi) M^-1."""
    return vee(M @ hat(xi) @ inv(M))


def rot_z(theta):
    """Return rotation matrices (..., 3, 3) about the origin."""
    theta = np.asarray(theta, dtype=float)
    return mat(np.stack(np.broadcast_arrays(0.0 * theta, 0.0 * theta, theta), axis=-1))


def trans_x(d):
    """Return translations (..., 3, 3) along x."""
    d = np.asarray(d, dtype=float)
    return mat(np.stack(np.broadcast_arrays(d, 0.0 * d, 0.0 * d), axis=-1))


def joint(kind, value):
    """Return the joint transform of a revolute or prismatic joint with value."""
    return rot_z(value) if kind == 'revolute' else trans_x(value)


def frames(lengths, types, base, base_link, base_pose, r):
    """
    Return (f, g, h) matrices (..., N, 3, 3) of every link by multiplying transforms.

    Mobile: relative to the base link's medial frame.  Fixed: joint 1 at base_pose
    carries f_1.  ``types`` has one entry per joint, ``r`` is ``(..., n)``.
    """
    r = np.asarray(r, dtype=float)
    batch = r.shape[:-1]
    N = len(lengths)
    eye = np.broadcast_to(np.eye(3), batch + (3, 3)).copy()
    f, g, h = [None] * N, [None] * N, [None] * N

    def fill_from_f(i):
        g[i] = f[i] @ trans_x(lengths[i] / 2.0)
        h[i] = f[i] @ trans_x(lengths[i])

    if base == 'fixed':
        T = eye @ mat(base_pose)
        for i in range(N):
            f[i] = T @ joint(types[i], r[..., i])[..., :, :]
            fill_from_f(i)
            T = h[i]
        return np.stack(f, -3), np.stack(g, -3), np.stack(h, -3)
    b = base_link
    g[b] = eye
    f[b] = eye @ trans_x(-lengths[b] / 2.0)
    h[b] = eye @ trans_x(lengths[b] / 2.0)
    # Distal links: joint k joins link k to link k + 1, f_{k+1} = h_k J(r_k).
    for i in range(b + 1, N):
        f[i] = h[i - 1] @ joint(types[i - 1], r[..., i - 1])
        fill_from_f(i)
    # Proximal links: h_k = f_{k+1} J(r_k)^-1.
    for i in range(b - 1, -1, -1):
        h[i] = f[i + 1] @ inv(joint(types[i], r[..., i]))
        g[i] = h[i] @ trans_x(-lengths[i] / 2.0)
        f[i] = h[i] @ trans_x(-lengths[i])
    return np.stack(f, -3), np.stack(g, -3), np.stack(h, -3)


def chain_frames(desc, r):
    """Return reference (f, g, h) matrices for a description dict (see random_chain)."""
    return frames(desc['link_lengths'], desc['joint_types'], desc['base'],
                  desc['base_link'], desc['base_pose'], r)


def body_fd(matrix_fn, r, columns=None, eps=EPS):
    """
    Return the body-velocity Jacobian of matrix_fn by central differences.

    Column j is log(M(r - eps e_j)^-1 M(r + eps e_j)) / (2 eps).

    :param matrix_fn: r ``(B, n)`` -> matrices ``(B, ..., 3, 3)``
    :param r: joint values ``(n,)``
    :param columns: which columns (default all)
    :return: ``(..., 3, len(columns))``
    """
    r = np.asarray(r, dtype=float)
    columns = range(r.size) if columns is None else columns
    E = np.eye(r.size)[list(columns)] * eps                          # (k, n)
    M_plus, M_minus = matrix_fn(r + E), matrix_fn(r - E)              # (k, ..., 3, 3)
    xi = vee(log_near_identity(inv(M_minus) @ M_plus)) / (2.0 * eps)  # (k, ..., 3)
    return np.moveaxis(xi, 0, -1)


def coordinate_fd(fn, r, eps=EPS):
    """Return d fn / d r by central differences; fn maps ``(B, n)`` -> ``(B, ...)``."""
    r = np.asarray(r, dtype=float)
    E = np.eye(r.size) * eps
    return np.moveaxis((fn(r + E) - fn(r - E)) / (2.0 * eps), 0, -1)


def base_fd(relative_fn, eps=EPS):
    """
    Return d/dt of world poses W exp(t xi_k) P at t = 0 as body velocities (..., 3, 3).

    Column k moves the base by exp(t e_k) on the left of the base-relative
    matrices P = relative_fn() (any world placement W of the base cancels, but a
    random one is used anyway so that a left/right mix-up would show).
    """
    P = relative_fn()
    W = mat([0.7, -1.3, 2.1])
    columns = []
    for k in range(3):
        step = np.zeros(3)
        step[k] = eps
        plus = W @ expm(hat(step)) @ P
        minus = W @ expm(hat(-step)) @ P
        columns.append(vee(log_near_identity(inv(minus) @ plus)) / (2.0 * eps))
    return np.stack(columns, axis=-1)


def random_chain(rng, N, base, all_types=None, base_link=None, masses=True):
    """
    Return a random chain description dict (keyword arguments of Chain.from_description).

    Lengths in [0.3, 1.5], masses in [0.5, 3], joint types random unless given,
    base link random unless given, fixed base_pose random and away from identity.
    """
    n = N - 1 if base == 'mobile' else N
    if all_types is None:
        types = [('revolute', 'prismatic')[k] for k in rng.integers(0, 2, size=n)]
    elif isinstance(all_types, str):
        types = [all_types] * n
    else:
        types = list(all_types)
    desc = {
        'link_names': [f'link_{i}' for i in range(N)],
        'link_lengths': rng.uniform(0.3, 1.5, size=N),
        'joint_names': [f'joint_{k}' for k in range(n)],
        'joint_types': types,
        'link_masses': rng.uniform(0.5, 3.0, size=N) if masses else None,
        'base': base,
        'base_link': int(rng.integers(0, N)) if base_link is None else base_link,
        'base_pose': np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)]),
    }
    if base == 'fixed':
        desc['base_link'] = 0
    return desc


def random_joints(rng, types, size=()):
    """Return random joint values away from zero: angles in +-[0.2, 2.5], deltas +-[0.1, 0.6]."""
    types = list(types)
    n = len(types)
    magnitude = np.where([t == 'revolute' for t in types],
                         rng.uniform(0.2, 2.5, size=size + (n,)),
                         rng.uniform(0.1, 0.6, size=size + (n,)))
    return magnitude * rng.choice([-1.0, 1.0], size=size + (n,))

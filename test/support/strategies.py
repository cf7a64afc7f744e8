"""
Hypothesis strategies shared by the property tests: random chains and a scaled closeness check.

max_examples, derandomize and database come from the hypothesis profile that
test/conftest.py loads (PLANAR_KINEMATICS_HYPOTHESIS: fast, the default, or thorough).
"""

from hypothesis import HealthCheck, settings, strategies as st
import numpy as np

PROPERTY_SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def floats(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


@st.composite
def chains(draw, max_links=40, min_links=1, bases=('mobile', 'fixed')):
    """Draw (description, r, r_dot, xi_b) for a random chain of min_links to max_links."""
    N = draw(st.integers(min_links, max_links))
    base = draw(st.sampled_from(list(bases)))
    n = N - 1 if base == 'mobile' else N
    desc = {
        'link_names': [f'link_{i}' for i in range(N)],
        'link_lengths': np.array(draw(st.lists(floats(0.05, 2.0), min_size=N, max_size=N))),
        'joint_names': [f'joint_{k}' for k in range(n)],
        'joint_types': draw(st.lists(st.sampled_from(['revolute', 'prismatic']),
                                     min_size=n, max_size=n)),
        'link_masses': np.array(draw(st.lists(floats(0.1, 5.0), min_size=N, max_size=N))),
        'base': base,
        'base_link': draw(st.integers(0, N - 1)) if base == 'mobile' else 0,
        'base_pose': np.array(draw(st.tuples(floats(-5, 5), floats(-5, 5), floats(-4, 4)))),
    }
    r = np.array(draw(st.lists(floats(-3.0, 3.0), min_size=n, max_size=n)))
    r_dot = np.array(draw(st.lists(floats(-2.0, 2.0), min_size=n, max_size=n)))
    xi_b = np.array(draw(st.tuples(floats(-2, 2), floats(-2, 2), floats(-2, 2))))
    return desc, r, r_dot, xi_b


def close(actual, expected, tol):
    # Absolute tolerance scaled by the size of the values (long chains reach ~100 m).
    scale = 1.0 + np.max(np.abs(expected), initial=0.0)
    np.testing.assert_allclose(actual, expected, atol=tol * scale, rtol=0.0)


@st.composite
def layouts(draw, max_links=40, min_links=1, bases=('mobile', 'fixed')):
    """
    Draw (description, r, r_dot, xi_b) of a chain with its joints anywhere in the plane.

    Each joint between links is, at random, the seeds' (l, 0, 0), a turned one
    (l, 0, theta), a free one (l cos phi, l sin phi, theta) (offsets off x,
    bent zero poses) or one at the previous joint (0, 0, theta), a link of length
    0; every prismatic joint slides at a random angle.
    """
    desc, r, r_dot, xi_b = draw(chains(max_links, min_links, bases))
    origins = []
    for length in desc['link_lengths'][:-1]:
        kind = draw(st.sampled_from(['seeds', 'turned', 'free', 'free', 'coincident']))
        theta = 0.0 if kind == 'seeds' else draw(floats(-np.pi, np.pi))
        phi = draw(floats(-np.pi, np.pi)) if kind == 'free' else 0.0
        length = 0.0 if kind == 'coincident' else length
        origins.append((length * np.cos(phi), length * np.sin(phi), theta))
    desc['joint_origins'] = np.array(origins).reshape(-1, 3)
    desc['link_lengths'] = np.append(np.hypot(*desc['joint_origins'][:, :2].T),
                                     desc['link_lengths'][-1])
    desc['prismatic_angles'] = np.array(draw(st.lists(
        floats(-np.pi, np.pi), min_size=len(r), max_size=len(r))))
    return desc, r, r_dot, xi_b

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

"""
The batch entry points run their matrix products on one BLAS thread, and restore the caller's.

Measured through threadpoolctl, which reads the BLAS library's own thread
count: inside a batch call (seen from a kernel the call makes) it is 1, and
after the call it is what the caller had set.
"""

import numpy as np
from planar_kinematics.core import body_frame as body_frame_module
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.kernels import Kernels
from planar_kinematics.core.threads import single_threaded_blas
import pytest
from threadpoolctl import threadpool_info, threadpool_limits


def blas_threads():
    """Return the thread count of every loaded BLAS library."""
    return [lib['num_threads'] for lib in threadpool_info() if lib['user_api'] == 'blas']


@pytest.fixture
def two_threads():
    if not blas_threads():
        pytest.skip('numpy has no BLAS that threadpoolctl controls')
    with threadpool_limits(2, user_api='blas'):
        assert set(blas_threads()) == {2}
        yield


def test_decorated_function_runs_on_one_thread_and_restores(two_threads):
    seen = []

    @single_threaded_blas
    def outer():
        seen.append(blas_threads())
        inner()

    @single_threaded_blas
    def inner():
        seen.append(blas_threads())

    outer()
    assert all(set(counts) == {1} for counts in seen) and len(seen) == 2
    assert set(blas_threads()) == {2}
    with pytest.raises(ZeroDivisionError):
        single_threaded_blas(lambda: 1 / 0)()
    assert set(blas_threads()) == {2}


def test_batch_entry_points_limit_their_products(two_threads, monkeypatch):
    rng = np.random.default_rng(0)
    chain = Chain.from_description([f'l{i}' for i in range(10)], rng.uniform(0.5, 1.5, 10),
                                   [f'j{k}' for k in range(9)])
    bf = BodyFrame.from_description(chain, 'com_mean')
    r, r_dot, xi = rng.normal(size=(600, 9)), rng.normal(size=(600, 9)), rng.normal(size=(600, 3))
    seen = []
    planar = Kernels.planar

    def spy(self, *args, **kwargs):
        seen.append(blas_threads())
        return planar(self, *args, **kwargs)

    monkeypatch.setattr(Kernels, 'planar', spy)
    chain.body_velocities(r, r_dot, xi)
    chain.forward_kinematics(r)
    bf.beta(r)
    bf.jacobian(r)
    bf.xi_b_from_xi_beta(r, r_dot, xi)
    assert len(seen) == 5 and all(set(counts) == {1} for counts in seen), seen
    batch = []
    inner = body_frame_module._body_velocities
    monkeypatch.setattr(body_frame_module, '_body_velocities',
                        lambda *a: batch.append(blas_threads()) or inner(*a))
    body_velocities(bf, r, r_dot, xi)
    bf.xi_beta(r, r_dot, xi)
    assert len(batch) == 4 and all(set(counts) == {1} for counts in batch), batch
    assert set(blas_threads()) == {2}

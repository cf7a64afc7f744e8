"""
planar_kinematics_bag with body_frame.type principal_axes: a U in the stream is skipped.

The tool runs as a subprocess on a bag written here.  The chain has long end
links joined by a short one, so the shape (pi/2, pi/2) is a U whose ends lie
across the major axis: the chassis has no sign there.  The tool skips that joint
state (and says why), writes every other one, and the written twists equal
the core's batch path (``body_velocities``, another route than the per-message
update the tool runs) to 1e-12 relative, for both twist.input_frame values.
"""

import math

import numpy as np
import pytest
from support import chains
from support.model import Model, write_params
from support.tools import (input_records, read_bag, run_tool, smooth_inputs, split, stamp_of,
                           write_bag, xi_of)

U_CHAIN = dict(chains.U_CHAIN, **{'body_frame.offset': [0.2, 0.0, -0.3],
                                  'publish.frames': ['medial', 'distal']})
UNDEFINED = 4


@pytest.mark.parametrize('input_frame', ['base', 'body'])
def test_the_bag_tool_skips_a_u_and_writes_the_other_shapes(tmp_path, input_frame):
    params = dict(U_CHAIN, **{'twist.input_frame': input_frame})
    path = write_params(tmp_path / 'params.yaml', params)
    model = Model.from_file(path)
    times, r, r_dot, xi = smooth_inputs(2, 10, seed=11)
    r = 0.5 * r + 0.4                      # clear of the U and of isotropy
    r[UNDEFINED] = [math.pi / 2, math.pi / 2]
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot, xi))
    result = run_tool('planar_kinematics_bag', '--params', path, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    assert ('skipped 1 joint state(s): joint_states at' in result.stdout
            and 'principal_axes is undefined at this shape' in result.stdout
            and 'projection on the major axis vanishes' in result.stdout), result.stdout
    assert 'Traceback' not in result.stderr and 'Warning' not in result.stderr, result.stderr
    out = read_bag(tmp_path / 'out')
    kept = [k for k in range(len(times)) if k != UNDEFINED]
    assert set(out) == set(model.topic_table())
    for topic, records in out.items():
        assert [stamp_of(msg) for _, _, msg in records] == [split(times[k]) for k in kept]
        for (_, _, msg), k in zip(records, kept):
            expected = np.asarray(model.expected(r[k], r_dot[k], xi[k])[topic])
            actual = np.asarray(xi_of(msg))
            assert np.all(np.isfinite(actual))
            assert np.max(np.abs(actual - expected)) <= 1e-12 * np.max(np.abs(expected)), (
                topic, k, actual, expected)

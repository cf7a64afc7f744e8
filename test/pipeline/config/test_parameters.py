"""
The parameters' cross-checks (planar_kinematics.pipeline.config.parameters) on frame ids.

A frame id is what TF and every subscriber look a frame up by: frame_prefix
followed by the name.  The world frame's id (odometry.world_frame, taken as
written: no frame_prefix added) must differ from every id the node gives its
own frames, and may equal a name that the prefix turns into another id.
"""

from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from support.chains import TAIL_MID_HEAD

CHAIN = dict(TAIL_MID_HEAD, **{'odometry.enabled': True})


@pytest.mark.parametrize('prefix, body', [('', 'body'), ('r/', 'body'), ('fleet/r2/', 'trunk')])
def test_the_world_frame_may_not_be_beta_s_frame_id(prefix, body):
    values = dict(CHAIN, **{'frame_prefix': prefix, 'body_frame.name': body})
    with pytest.raises(ValueError) as error:
        build_config(dict(values, **{'odometry.world_frame': prefix + body}))
    assert str(error.value).startswith(f'odometry.world_frame = {prefix + body!r} is the body '
                                       'frame id'), str(error.value)
    # The bare name under a prefix is another frame id: accepted.
    if prefix:
        config = build_config(dict(values, **{'odometry.world_frame': body}))
        assert config.odometry.world_frame == body
        assert config.frame_prefix + config.body_frame.name != config.odometry.world_frame


def test_the_world_frame_may_not_be_a_broadcast_link_s_frame_id():
    values = dict(CHAIN, **{'frame_prefix': 'r/', 'tf.enabled': True,
                            'publish.frames': ['medial']})
    with pytest.raises(ValueError, match="^tf.enabled = true: link frame 'mid' has the frame id "
                                         r"of odometry.world_frame \('r/mid'\)"):
        build_config(dict(values, **{'odometry.world_frame': 'r/mid'}))
    config = build_config(dict(values, **{'odometry.world_frame': 'mid'}))
    assert config.odometry.world_frame == 'mid'

"""
The robot description: a URDF (robot_description) into a planar chain.

- :mod:`.urdf`: ``chain_description`` (URDF text -> ``UrdfChain``), ``momentum_inertials``.
- :mod:`.urdf_frames`: the URDF frames' 6-D twists and 3-D poses (``UrdfInputs``).
- :mod:`.urdf_tree`, :mod:`.urdf_plane`, :mod:`.urdf_inertial`: parsing and the tree, the
  joints' plane, the links' inertials.

Imports core only (and :mod:`planar_kinematics.pipeline.errors`): the bottom of pipeline.
"""

__all__ = ['urdf', 'urdf_frames', 'urdf_inertial', 'urdf_plane', 'urdf_tree']

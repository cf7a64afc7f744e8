"""
The configuration: both nodes' parameters declared once, read, checked and built.

- :mod:`.schema`: ``PARAMETERS`` and ``GAIT_DRIVER_PARAMETERS``, a ``ParameterSpec`` each
  (type, default, validators, meaning).
- :mod:`.parameters`: ``build_config`` and ``config_from_file``, the kinematics node's
  values into a ``Config``, whose sections live in :mod:`.sections`.
- :mod:`.driver_config`: ``gait_from_values`` and ``driver_options``, the gait driver's.
- :mod:`.params_file` and :mod:`.ros_args`: what rcl reads (params files, ``--ros-args``).

Imports core, locomotion and :mod:`planar_kinematics.pipeline.description`; never runtime.
"""

__all__ = ['driver_config', 'parameters', 'params_file', 'ros_args', 'schema', 'sections']

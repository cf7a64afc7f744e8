"""
The node's ROS parameters, declared and read from the one declaration (pipeline/schema.py).

Every :data:`~planar_kinematics.pipeline.config.schema.PARAMETERS` spec becomes one
declared parameter with its description and constraints; :func:`declare` also
installs :func:`typed`, which stores each value with the type of its spec.
"""

from planar_kinematics.pipeline.config.params_file import unknown_parameters
from planar_kinematics.pipeline.config.schema import PARAMETERS
from planar_kinematics.pipeline.runtime.manager import UNSET
from planar_kinematics.ros.runtime import parameter_overrides
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.parameter import Parameter

_ROS_TYPES = {'bool': Parameter.Type.BOOL, 'double': Parameter.Type.DOUBLE,
              'integer': Parameter.Type.INTEGER, 'string': Parameter.Type.STRING,
              'double[]': Parameter.Type.DOUBLE_ARRAY, 'string[]': Parameter.Type.STRING_ARRAY}
_ARRAYS = {Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY, Parameter.Type.INTEGER_ARRAY,
           Parameter.Type.DOUBLE_ARRAY, Parameter.Type.STRING_ARRAY}


def declare(node):
    """
    Declare PARAMETERS on a node, each holding a value of its own type from the start.

    Dynamic typing lets a value of a wrong type through to build_config, which
    names the parameter; but a number where a double is expected is stored as
    a double (1 -> 1.0, [1, 2] -> [1.0, 2.0], by a pre-set callback, so also
    when set later), and a required or derived default is an empty value of
    its type ([] for chain.link_masses: the lengths), never NOT_SET (``[]`` in a
    params file, which rcl gives as NOT_SET, is an empty list of the parameter's
    type).
    """
    # Each takes its override (params files, -p, parameter_overrides) or its default;
    # set again below, through the pre-set callback that types them.
    declared = [node.declare_parameter(name, _default(name).value, ParameterDescriptor(
        description=spec.text, additional_constraints=spec.constraints,
        dynamic_typing=True)) for name, spec in PARAMETERS.items()]
    node.add_pre_set_parameters_callback(typed)
    node.set_parameters([_empty(p) if p.type_ == Parameter.Type.NOT_SET else p
                         for p in declared])


def values(node, changes=()):
    """Return {name: value} of every parameter of PARAMETERS, with changes applied."""
    out = {name: node.get_parameter(name).value for name in PARAMETERS}
    out.update((p.name, p.value) for p in changes)
    return out


def changed(changes):
    """Return {name: value} of a parameter change, UNSET for a parameter unset."""
    return {p.name: UNSET if p.type_ == Parameter.Type.NOT_SET else p.value for p in changes}


def declared(changes):
    """Return True when a change names a parameter of PARAMETERS."""
    return any(p.name in PARAMETERS for p in changes)


def parameters_of(values_by_name):
    """Return the Parameters that set {name: value}."""
    return [Parameter(name, value=value) for name, value in values_by_name.items()]


def warn_unknown(node):
    """Warn once for every override of a node that names no declared parameter."""
    declared = node.list_parameters([], 0).names
    for text in unknown_parameters(parameter_overrides(node), declared):
        node.get_logger().warning(text)


def _default(name):
    """Return a parameter's default as a typed Parameter (None: an empty list)."""
    spec = PARAMETERS[name]
    return Parameter(name, _ROS_TYPES[spec.kind], [] if spec.default is None else spec.default)


def _empty(parameter):
    """Return an empty list of a parameter's type (rcl's NOT_SET of ``[]`` in a params file)."""
    kind = PARAMETERS[parameter.name].kind
    return Parameter(parameter.name, _ROS_TYPES[kind] if kind.endswith('[]')
                     else Parameter.Type.STRING_ARRAY, [])   # not a list: build_config names it


def typed(parameters):
    """
    Pre-set callback: numbers where doubles are expected become doubles.

    An integer (list) for a double (list) parameter, and an empty list of any
    type (or none: rcl gives ``[]`` in a params file as NOT_SET) for a list
    parameter, are stored with the parameter's own type.  Anything else is left
    for build_config to accept or name.
    """
    out = []
    for p in parameters:
        kind = PARAMETERS[p.name].kind if p.name in PARAMETERS else None
        if kind == 'double' and p.type_ == Parameter.Type.INTEGER:
            p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
        elif kind == 'double[]' and p.type_ == Parameter.Type.INTEGER_ARRAY:
            p = Parameter(p.name, Parameter.Type.DOUBLE_ARRAY, [float(v) for v in p.value])
        elif kind is not None and kind.endswith('[]') and p.type_ in _ARRAYS and not len(
                p.value):
            p = Parameter(p.name, _ROS_TYPES[kind], [])
        out.append(p)
    return out

"""Declare the machine parameters on a node, with descriptors and ranges.

The only place that turns :data:`mecant_leg_ctrl.params.SCHEMA` into ROS 2
parameter declarations, so every node exposes the same names, descriptions
and ranges. Values come from the YAML file (``--params-file`` or
``parameter_overrides``); when a node is started without them, the file's
values are the defaults, so the file stays the one source of truth.
"""
from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType
from rclpy.node import Node

from mecant_leg_ctrl import params as P

_TYPES = {float: ParameterType.PARAMETER_DOUBLE, int: ParameterType.PARAMETER_INTEGER,
          bool: ParameterType.PARAMETER_BOOL, str: ParameterType.PARAMETER_STRING,
          list: ParameterType.PARAMETER_DOUBLE_ARRAY}


def descriptor(name: str, spec: P.Spec) -> ParameterDescriptor:
    """A ParameterDescriptor with description, type, range and read-only flag."""
    desc = ParameterDescriptor(name=name, type=_TYPES[spec.kind], description=spec.description,
                               read_only=spec.read_only)
    if spec.choices:
        desc.additional_constraints = 'one of: ' + ', '.join(spec.choices)
    if spec.kind is float and spec.lo is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(spec.lo), to_value=float(spec.hi))]
    if spec.kind is int and spec.lo is not None:
        desc.integer_range = [IntegerRange(from_value=int(spec.lo), to_value=int(spec.hi))]
    if spec.kind is list and spec.lo is not None:
        desc.additional_constraints = f'each element in [{spec.lo:g}, {spec.hi:g}]'
    return desc


def declare_machine_parameters(node: Node, prefixes: tuple[str, ...]) -> dict:
    """Declare every schema parameter under ``prefixes``; return the validated values.

    Raises :class:`mecant_leg_ctrl.params.ParameterError` naming the first bad
    key, so a node with a bad configuration refuses to start.
    """
    defaults = P.load()
    values = {}
    for name, spec in P.SCHEMA.items():
        if not name.startswith(prefixes):
            continue
        param = node.declare_parameter(name, defaults[name], descriptor(name, spec))
        values[name] = param.value
    merged = dict(defaults)
    merged.update({k: (list(v) if isinstance(v, (list, tuple)) or hasattr(v, 'tolist') else v)
                   for k, v in values.items()})
    return P.validate(merged)


def validator(prefixes: tuple[str, ...]):
    """An ``add_on_set_parameters_callback`` callback that refuses bad run-time changes."""
    from rcl_interfaces.msg import SetParametersResult

    def check(changes):
        for change in changes:
            spec = P.SCHEMA.get(change.name)
            if spec is None or not change.name.startswith(prefixes):
                continue
            try:
                P.check_value(change.name, spec, list(change.value) if spec.kind is list else change.value)
            except P.ParameterError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)
    return check

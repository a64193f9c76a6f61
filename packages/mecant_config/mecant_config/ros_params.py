"""Declare the machine parameters on a node, with descriptors and ranges.

The only place that turns :data:`mecant_config.params.SCHEMA` into ROS 2
parameter declarations, so every node exposes the same names, descriptions
and ranges. Values come from the YAML file (``--params-file`` or
``parameter_overrides``); when a node is started without them, the file's
values are the defaults, so the file stays the one source of truth.
"""
from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType
from rclpy.node import Node

from mecant_config import params as P

#: The parameters of the lockstep's grids (:func:`mecant_config.timing.grids`), declared by every node.
LOCKSTEP_GRIDS = ('sim.sensor_period', 'leg_control.servo_period', 'body_control.period')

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

    Raises :class:`mecant_config.params.ParameterError` naming the first bad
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


def lockstep_qos(depth: int = 50):
    """QoS of every topic the lockstep waits on: reliable (a lost message would stall it) and
    transient local (a node that matches late still gets the first instants' messages)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def stop_on_signals() -> list[bool]:
    """SIGINT and SIGTERM set the returned flag (``flag[0]``) instead of interrupting whatever
    callback runs; a spin loop that checks it stops cleanly. Use with rclpy's own signal
    handlers off (``SignalHandlerOptions.NO``)."""
    import signal
    flag = [False]

    def stop(*_):
        flag[0] = True
    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    return flag


def wants_help(argv: list[str]) -> bool:
    """``-h`` or ``--help`` among the arguments before ``--ros-args``."""
    own = argv[1:argv.index('--ros-args')] if '--ros-args' in argv else argv[1:]
    return any(a in ('-h', '--help') for a in own)


def run_nodes(make_nodes, argv: list[str], usage: str) -> int:
    """A console script's life: ``--help`` prints ``usage`` and returns at once; otherwise rclpy is
    initialised with ``argv``, ``make_nodes()`` builds the nodes, and one EventsExecutor (its cost per
    message is a third of the SingleThreadedExecutor's, ``scripts/bench_graph.py --mode processes``)
    serves them until SIGINT or SIGTERM, which stop the process within a second without a traceback."""
    import sys

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions
    if wants_help(argv):
        print(usage)
        return 0
    stopping = stop_on_signals()
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    nodes = []
    try:
        nodes = make_nodes()
        executor = EventsExecutor()
        for n in nodes:
            executor.add_node(n)
        while rclpy.ok() and not stopping[0]:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:    # a configuration error: one line, no traceback
        from .params import ParameterError
        if not isinstance(exc, ParameterError):
            raise
        print(f'{argv[0]}: {exc}', file=sys.stderr)
        return 2
    finally:
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()
    return 0


def drain(node: Node, topics: tuple[str, ...] | None = None) -> int:
    """Take every message waiting in ``node``'s subscriptions (those of ``topics``, when given) and
    run its callback; returns how many.

    rclpy's EventsExecutor can drop the notification of a message (seen here on reliable,
    transient-local topics in one process): the message then sits in its reader until the next
    one arrives, which in the lockstep never comes, since everybody waits for it. A lockstep node
    that has waited a moment drains its subscriptions itself.
    """
    n = 0
    for sub in list(node.subscriptions):
        if topics is not None and sub.topic_name not in topics:
            continue
        while True:
            with sub.handle:
                got = sub.handle.take_message(sub.msg_type, sub.raw)
            if got is None:
                break
            sub.callback(got[0])
            n += 1
    return n

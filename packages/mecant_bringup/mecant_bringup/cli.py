"""The graph's services and topics from a shell, without the ros2 CLI (not in the PyPI wheels).

    python -m mecant_bringup.cli set-mode walk                # stand | motion | utility | walk
    python -m mecant_bringup.cli set-altitude 0.7
    python -m mecant_bringup.cli lift-legs 3 6                # no legs: all down
    python -m mecant_bringup.cli set-method two_phase --plane terrain
    python -m mecant_bringup.cli sim-event release-support 2
    python -m mecant_bringup.cli sim-event soil bog 0.5
    python -m mecant_bringup.cli sim-event push 0 2000 0 --duration 0.5 [--offset 1 0 0]
    python -m mecant_bringup.cli topics
    python -m mecant_bringup.cli echo /body/state [--count 3]

It joins the graph on ``ROS_DOMAIN_ID`` (or ``--domain``). A service answer
is printed; a refusal (``success`` false, or no answer within ``--timeout``)
exits with status 1 and says why.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

__all__ = ['main', 'call', 'describe_message']

MODES = ('stand', 'motion', 'utility', 'walk')
METHODS = ('pseudoinverse', 'two_phase', 'qp')
PLANES = ('body', 'terrain', 'force_normal')


def describe_message(m, indent: str = '') -> str:
    """A ROS message as indented ``field: value`` lines (what ``ros2 topic echo`` shows)."""
    lines = []
    for name in m.get_fields_and_field_types():
        v = getattr(m, name)
        if hasattr(v, 'get_fields_and_field_types'):
            lines.append(f'{indent}{name}:')
            lines.append(describe_message(v, indent + '  '))
        elif isinstance(v, (list, tuple)) and v and hasattr(v[0], 'get_fields_and_field_types'):
            lines.append(f'{indent}{name}:')
            for item in v:
                lines.append(f'{indent}-')
                lines.append(describe_message(item, indent + '  '))
        else:
            lines.append(f'{indent}{name}: {list(v) if not isinstance(v, (str, bytes)) and hasattr(v, "__len__") else v}')
    return '\n'.join(lines)


def _request(args):
    """(service type, service name, request) of a service sub-command."""
    from geometry_msgs.msg import Vector3
    from mecant_msgs.srv import LiftLegs, SetAltitude, SetBodyMode, SetDistributionMethod, SimEvent
    if args.command == 'set-mode':
        return SetBodyMode, 'body/set_mode', SetBodyMode.Request(mode=MODES.index(args.mode))
    if args.command == 'set-altitude':
        return SetAltitude, 'body/set_altitude', SetAltitude.Request(altitude=args.altitude)
    if args.command == 'lift-legs':
        return LiftLegs, 'body/lift_legs', LiftLegs.Request(legs=args.legs)
    if args.command == 'set-method':
        return SetDistributionMethod, 'body/set_distribution_method', SetDistributionMethod.Request(
            method=METHODS.index(args.method), plane=PLANES.index(args.plane))
    e = SimEvent.Request()
    if args.event == 'release-support':
        e.event, e.leg_id = SimEvent.Request.RELEASE_SUPPORT, int(args.values[0])
    elif args.event == 'soil':
        e.event, e.patch, e.value = SimEvent.Request.SET_SOIL, args.values[0], float(args.values[1])
    else:
        f = [float(v) for v in args.values]
        e.event, e.duration = SimEvent.Request.PUSH, args.duration
        e.force = Vector3(x=f[0], y=f[1], z=f[2])
        e.offset = Vector3(x=args.offset[0], y=args.offset[1], z=args.offset[2])
    return SimEvent, 'sim/event', e


def call(node, srv_type, name: str, request, timeout: float = 5.0) -> tuple[bool, str]:
    """Call a service from ``node`` (spun here): (success, message)."""
    client = node.create_client(srv_type, name)
    try:
        if not client.wait_for_service(timeout_sec=timeout):
            return False, f'no {name} service on domain {node.context.get_domain_id()} within {timeout:g} s ' \
                          f'(is the graph running? same ROS_DOMAIN_ID?)'
        future = client.call_async(request)
        _executor(node).spin_until_future_complete(future, timeout_sec=timeout)
        if not future.done():
            return False, f'{name}: no answer within {timeout:g} s'
        r = future.result()
        return bool(r.success), r.message
    finally:
        node.destroy_client(client)


def _executor(node):
    """A single-threaded executor of ``node``'s own context (rclpy's global one has the default context)."""
    from rclpy.executors import SingleThreadedExecutor
    ex = getattr(node, '_cli_executor', None)
    if ex is None:
        ex = node._cli_executor = SingleThreadedExecutor(context=node.context)
        ex.add_node(node)
    return ex


def _discover(node, timeout: float) -> list[tuple[str, list[str]]]:
    """The graph's topics, once discovery has settled (no new topic for 0.5 s) or ``timeout`` passed."""
    own = {'/parameter_events', '/rosout'}
    end, seen, changed = time.monotonic() + timeout, set(), time.monotonic()
    while time.monotonic() < end:
        _executor(node).spin_once(timeout_sec=0.1)
        now = {t for t, _ in node.get_topic_names_and_types()}
        if now != seen:
            seen, changed = now, time.monotonic()
        elif seen - own and time.monotonic() - changed > 0.5:
            break
    return sorted(node.get_topic_names_and_types())


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog='python -m mecant_bringup.cli', description=__doc__.splitlines()[0])
    ap.add_argument('--domain', type=int, help='ROS domain (default: ROS_DOMAIN_ID or 0)')
    ap.add_argument('--timeout', type=float, default=5.0, help='seconds to wait for a service or a message')
    sub = ap.add_subparsers(dest='command', required=True)
    sub.add_parser('set-mode', help='body mode').add_argument('mode', choices=MODES)
    sub.add_parser('set-altitude', help='altitude reference [m]').add_argument('altitude', type=float)
    sub.add_parser('lift-legs', help='hold these legs in the air (none: all down)').add_argument(
        'legs', type=int, nargs='*')
    m = sub.add_parser('set-method', help='force distribution method')
    m.add_argument('method', choices=METHODS)
    m.add_argument('--plane', choices=PLANES, default='body')
    e = sub.add_parser('sim-event', help='a simulator event')
    e.add_argument('event', choices=('release-support', 'soil', 'push'))
    e.add_argument('values', nargs='+', help='release-support LEG | soil PATCH SCALE | push FX FY FZ')
    e.add_argument('--duration', type=float, default=0.5, help='push: seconds')
    e.add_argument('--offset', type=float, nargs=3, default=[0.0, 0.0, 0.0], help='push: point, body frame [m]')
    sub.add_parser('topics', help='list the graph\'s topics and types')
    echo = sub.add_parser('echo', help='print messages of a topic')
    echo.add_argument('topic')
    echo.add_argument('--count', type=int, default=1)
    return ap


def _check_event(ap, args) -> None:
    n = {'release-support': 1, 'soil': 2, 'push': 3}[args.event]
    if len(args.values) != n:
        ap.error(f'sim-event {args.event} takes {n} value(s), got {len(args.values)}')
    try:
        if args.event == 'push':
            [float(v) for v in args.values]
        elif args.event == 'soil':
            float(args.values[1])
        else:
            int(args.values[0])
    except ValueError:
        ap.error(f'sim-event {args.event}: {args.values} are not numbers where numbers are needed')


def main(argv=None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    if args.command == 'sim-event':
        _check_event(ap, args)
    import rclpy
    from rclpy.node import Node
    context = rclpy.Context()
    domain = args.domain if args.domain is not None else int(os.environ.get('ROS_DOMAIN_ID', '0'))
    rclpy.init(context=context, domain_id=domain)
    node = Node(f'mecant_cli_{os.getpid()}', context=context)
    try:
        if args.command == 'topics':
            topics = _discover(node, args.timeout)
            for topic, types in topics:
                print(f'{topic}  [{", ".join(types)}]')
            return 0 if topics else 1
        if args.command == 'echo':
            return _echo(node, args)
        ok, message = call(node, *_request(args), timeout=args.timeout)
        print(message or ('ok' if ok else 'refused'), file=sys.stdout if ok else sys.stderr)
        return 0 if ok else 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def _echo(node, args) -> int:
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from .recorder import get_message
    topic = args.topic if args.topic.startswith('/') else '/' + args.topic
    end = time.monotonic() + args.timeout
    types = {}
    while time.monotonic() < end and topic not in types:
        _executor(node).spin_once(timeout_sec=0.1)
        types = dict(node.get_topic_names_and_types())
    if topic not in types:
        print(f'echo: no topic {topic} within {args.timeout:g} s', file=sys.stderr)
        return 1
    got = []
    node.create_subscription(get_message(types[topic][0]), topic, got.append,
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    while len(got) < args.count and time.monotonic() < end + args.timeout:
        _executor(node).spin_once(timeout_sec=0.1)
    for m in got[:args.count]:
        print(describe_message(m) + '\n---')
    return 0 if len(got) >= args.count else 1


if __name__ == '__main__':
    sys.exit(main())

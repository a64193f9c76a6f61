#!/usr/bin/env python3
"""Drive MECANT I: the graph in real time, standing, waiting for its operator.

    python scripts/drive.py [--keyboard | --device /dev/input/js0 | --script joy.yaml]
                            [--scenario flat] [--processes] [--view [HOST:]PORT] [--bag DIR]
                            [--duration S] [--seed N] [--set NAME=VALUE ...]

The machine starts standing in body mode ``stand``. The joystick's axes and
its enable (dead-man) button drive the body as the body controller's ``joy.*``
parameters say; the radio's buttons (``operator.*`` in mecant1.yaml) select the
body mode (stand, motion, utility, walk) and step the altitude reference.
With ``--keyboard`` (the default on a terminal) the keys are printed at the
start. ``--view 8765`` serves the live Foxglove view (docs/VIEW.md),
``--bag DIR`` records every topic (closed cleanly on Ctrl-C). One process by
default, ``--processes`` one OS process per node. Without ``--duration`` it runs
until Ctrl-C (a script: until its last entry and 2 s more).
"""
from __future__ import annotations

import argparse
import contextlib
import math
import pathlib
import sys

from mecant_bringup.joy import JsDevice, Keyboard, Script
from mecant_bringup.teleop import Teleop, keyboard_reader
from mecant_bringup.view import address
from mecant_config import params as P


def _helpers(node, args, p, read):
    """The operator, the view and the recorder on ``node``'s graph; returns what must be closed."""
    from mecant_bringup.recorder import BagRecorder
    from mecant_bringup.view import start_view
    teleop = Teleop(node, read, p)
    closers = []
    if args.view:
        closers.append(start_view(node, p, args.scenario, args.view))
    if args.bag:
        closers.append(BagRecorder(node, args.bag))
    return teleop, closers


def run_in_process(args, p, read) -> None:
    from mecant_bringup.graph import MachineGraph
    with MachineGraph(args.scenario, seed=args.seed, overrides=args.set) as g:
        node = g.helper('operator')
        _, closers = _helpers(node, args, p, read)
        try:
            g.run(args.duration, real_time_factor=1.0)
        finally:
            for c in closers:
                c.close()


def run_processes(args, p, read) -> None:
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from mecant_bringup.processes import start_graph, stop_graph
    procs, domain = start_graph(args.scenario, args.duration, seed=args.seed, real_time_factor=1.0,
                                overrides=args.set)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = Node('operator', context=context, parameter_overrides=[Parameter('use_sim_time', value=True)])
    ex = EventsExecutor(context=context)          # as every node process: a recorder here takes every message
    ex.add_node(node)
    _, closers = _helpers(node, args, p, read)
    print(f'graph on ROS_DOMAIN_ID={domain} (python -m mecant_bringup.cli --domain {domain} topics)')
    try:
        while procs['sim'].poll() is None:
            ex.spin_once(timeout_sec=0.1)
    finally:
        for c in closers:
            c.close()
        stop_graph(procs)
        rclpy.try_shutdown(context=context)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group()
    src.add_argument('--keyboard', action='store_true', help='the terminal\'s keys (default on a terminal)')
    src.add_argument('--device', help='a Linux joystick device, e.g. /dev/input/js0 (re-plug handled)')
    src.add_argument('--script', help='a timed joystick sequence: YAML [{t, axes, buttons}] or a run file')
    ap.add_argument('--scenario', default='flat')
    ap.add_argument('--processes', action='store_true', help='one OS process per node')
    ap.add_argument('--view', type=address, metavar='[HOST:]PORT', help='serve the live Foxglove view')
    ap.add_argument('--bag', type=pathlib.Path, help='record every topic to this bag directory')
    ap.add_argument('--duration', type=float, help='simulated seconds (default: until Ctrl-C)')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE', help='override a parameter')
    args = ap.parse_args(argv)
    try:
        args.set = P.parse_overrides(args.set)
    except ValueError as exc:
        print(f'drive: {exc}', file=sys.stderr)
        return 2
    p = P.load(overrides=args.set)
    start = [None]

    if args.script:
        script = Script.load(args.script)
        args.duration = args.duration or script.end + 2.0

        def read():      # the script's time runs from the first read, once the body controller is there
                         # (wall time: the graph runs in real time)
            import time
            now = time.monotonic()
            start[0] = now if start[0] is None else start[0]
            return script.read(now - start[0])
        reader = contextlib.nullcontext(read)
    elif args.device:
        reader = contextlib.nullcontext(JsDevice(args.device).read)
    else:
        if not sys.stdin.isatty():
            print('drive: no terminal for --keyboard; give --device or --script', file=sys.stderr)
            return 2
        keyboard = Keyboard()
        print(f'keyboard: {keyboard.HELP}')
        reader = keyboard_reader(keyboard)
    args.duration = args.duration or math.inf
    with reader as read:
        try:
            (run_processes if args.processes else run_in_process)(args, p, read)
        except KeyboardInterrupt:
            print('\nstopped' + (f'; bag in {args.bag}' if args.bag else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main())

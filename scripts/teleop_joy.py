#!/usr/bin/env python3
"""Publish sensor_msgs/Joy from a gamepad, the keyboard or a scripted sequence (20 Hz).

    python scripts/teleop_joy.py --device /dev/input/js0      # a real gamepad (re-plug handled)
    python scripts/teleop_joy.py --keyboard                   # w/s a/d q/e, space = enable (dead-man)
    python scripts/teleop_joy.py --script joy.yaml            # [{t, axes, buttons}] or a run file

Default axes follow the body controller (``joy.axis_vx`` 1, ``joy.axis_vy``
0, ``joy.axis_wz`` 3, ``joy.enable_button`` 4); remap there. With no
source of input nothing is published, which the body controller treats as
the dead-man released (``body_control.joy_timeout``). The radio's buttons
(``operator.*``: 0-3 stand/motion/utility/walk, 5/6 altitude up/down; keys
1-4, +/-) call the body controller's services. A script runs on wall time;
``scripts/drive.py`` starts a graph and drives it in one command.
"""
from __future__ import annotations

import argparse
import contextlib
import sys
import time

import rclpy
from rclpy.node import Node

from mecant_bringup.joy import JsDevice, Keyboard, Script
from mecant_bringup.teleop import Teleop, keyboard_reader
from mecant_config import params as P


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument('--device', help='Linux joystick device, e.g. /dev/input/js0')
    src.add_argument('--keyboard', action='store_true')
    src.add_argument('--script', help='YAML joystick sequence')
    ap.add_argument('--rate', type=float, default=20.0)
    args, ros_args = ap.parse_known_args()
    rclpy.init(args=[sys.argv[0], *ros_args])
    node = Node('teleop_joy')
    if args.device:
        reader = contextlib.nullcontext(JsDevice(args.device, node.get_logger().info).read)
    elif args.keyboard:
        keyboard = Keyboard()
        node.get_logger().info(f'keyboard: {keyboard.HELP}')
        reader = keyboard_reader(keyboard)
    else:
        script, start = Script.load(args.script), []

        def read():          # the script's time starts at the first read, once the body controller answers
            start[:] = start or [time.monotonic()]
            t = time.monotonic() - start[0]
            if t > script.end + 1.0:
                raise SystemExit(0)
            return script.read(t)
        reader = contextlib.nullcontext(read)
    try:
        with reader as read:
            Teleop(node, read, P.load(), rate=args.rate)
            rclpy.spin(node)
    except (KeyboardInterrupt, SystemExit):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())

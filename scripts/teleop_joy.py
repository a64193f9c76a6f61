#!/usr/bin/env python3
"""Publish sensor_msgs/Joy from a gamepad, the keyboard or a scripted sequence (20 Hz).

    python scripts/teleop_joy.py --device /dev/input/js0      # a real gamepad (re-plug handled)
    python scripts/teleop_joy.py --keyboard                   # w/s a/d q/e, space = enable (dead-man)
    python scripts/teleop_joy.py --script joy.yaml            # [{t, axes, buttons}] or a run file

Default axes follow the body controller (``joy.axis_vx`` 1, ``joy.axis_vy``
0, ``joy.axis_wz`` 3, ``joy.enable_button`` 4); remap there. With no
source of input nothing is published, which the body controller treats as
the dead-man released after 0.5 s. Add ``--ros-args -p use_sim_time:=true``
to stamp and time a script by the simulator's clock.
"""
from __future__ import annotations

import argparse
import sys

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import Joy

from mecant_bringup.joy import JsDevice, Keyboard, Script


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
    pub = node.create_publisher(Joy, 'joy', 10)
    log = node.get_logger().info
    start = node.get_clock().now().nanoseconds * 1e-9
    term = None
    if args.device:
        source = JsDevice(args.device, log)
        read = source.read
    elif args.keyboard:
        import termios
        import tty
        source = Keyboard()
        term = termios.tcgetattr(sys.stdin)
        tty.setcbreak(sys.stdin.fileno())
        log('keyboard: w/s forward/back, a/d left/right, q/e turn, space toggles enable, Ctrl-C quits')

        def read():
            import select
            while select.select([sys.stdin], [], [], 0)[0]:
                source.feed(sys.stdin.read(1))
            return source.read()
    else:
        source = Script.load(args.script)

        def read():
            t = node.get_clock().now().nanoseconds * 1e-9 - start
            if t > source.end + 1.0:
                raise SystemExit(0)
            return source.read(t)

    def tick():
        state = read()
        if state is None:
            return
        m = Joy(axes=state[0], buttons=state[1])
        m.header.stamp = node.get_clock().now().to_msg()
        pub.publish(m)
    node.create_timer(1.0 / args.rate, tick)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, SystemExit):
        pass
    finally:
        if term is not None:
            import termios
            termios.tcsetattr(sys.stdin, termios.TCSADRAIN, term)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())

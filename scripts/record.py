#!/usr/bin/env python3
"""Record topics to a rosbag2 bag (MCAP) without losing what was received; recover a killed recording.

    python scripts/record.py OUT [TOPIC ...] [--split SECONDS]    # all topics when none are named
    python scripts/record.py --recover OUT                         # after a SIGKILL: rebuild OUT_recovered

Ctrl-C or SIGTERM finishes the bag (metadata and index) before exiting.
Pending data is flushed to disk every second, so a SIGKILL loses at most
the last second; ``--recover`` rebuilds a readable bag from every chunk that
reached the disk. ``--split`` starts a new bag every so many seconds. The
counts of recorded and lost messages per topic are printed at the end.
Add ``--ros-args -p use_sim_time:=true`` to stamp with the simulator's clock.
"""
from __future__ import annotations

import argparse
import pathlib
import signal
import sys

import rclpy
from rclpy.node import Node

from mecant_bringup.recorder import BagRecorder, recover


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('out', type=pathlib.Path)
    ap.add_argument('topics', nargs='*')
    ap.add_argument('--split', type=float, default=0.0, help='seconds per bag (0: one bag)')
    ap.add_argument('--recover', action='store_true', help='rebuild a bag whose recorder was killed')
    args, ros_args = ap.parse_known_args()
    if args.recover:
        mcaps = sorted(args.out.rglob('*.mcap'))
        if not mcaps:
            print(f'record: no .mcap under {args.out}', file=sys.stderr)
            return 2
        for m in mcaps:
            if (m.parent / 'metadata.yaml').exists():
                continue                       # that one was closed properly
            target = m.parent.with_name(m.parent.name + '_recovered')
            n = recover(m, target)
            print(f'recovered {n} messages from {m} into {target}')
        return 0
    rclpy.init(args=[sys.argv[0], *ros_args])
    node = Node('recorder')
    rec = BagRecorder(node, args.out, args.topics or None, split=args.split)
    signal.signal(signal.SIGTERM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt()))
    node.get_logger().info(f'recording {"all topics" if not args.topics else ", ".join(args.topics)} to {args.out}')
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        bags = rec.close()
        for topic in sorted(rec.counts):
            print(f'  {topic:40s} {rec.counts[topic]:8d} recorded {rec.lost.get(topic, 0):6d} lost')
        print(f'bag(s): {", ".join(str(b) for b in bags)}')
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Per-message cost of in-process delivery: SingleThreadedExecutor vs EventsExecutor.

Publishes N LegState messages to an in-process subscriber on a private
context and prints µs per delivered message for each executor and their
ratio. The test harness uses the cheaper one (EventsExecutor).
"""
import argparse
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile

from mecant_msgs.msg import LegState

N = 2000


def measure(make_executor) -> float:
    ctx = Context()
    rclpy.init(context=ctx, domain_id=77)
    ex = make_executor(ctx)
    node = Node('bench', context=ctx)
    ex.add_node(node)
    got = []
    node.create_subscription(LegState, 'bench', got.append, QoSProfile(depth=N))
    pub = node.create_publisher(LegState, 'bench', QoSProfile(depth=N))
    msg = LegState(leg_id=1)
    while pub.get_subscription_count() == 0:
        ex.spin_once(timeout_sec=0.01)
    t = time.perf_counter()
    for _ in range(N):
        pub.publish(msg)
        ex.spin_once(timeout_sec=0.1)
    while len(got) < N and time.perf_counter() - t < 30:
        ex.spin_once(timeout_sec=0.01)
    per = (time.perf_counter() - t) / max(len(got), 1) * 1e6
    node.destroy_node()
    ex.shutdown()
    rclpy.try_shutdown(context=ctx)
    return per


def main():
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    single = measure(lambda c: SingleThreadedExecutor(context=c))
    events = measure(lambda c: EventsExecutor(context=c))
    print(f'SingleThreadedExecutor: {single:.1f} µs/message')
    print(f'EventsExecutor:         {events:.1f} µs/message')
    print(f'ratio single/events: {single / events:.1f}x')


if __name__ == '__main__':
    main()

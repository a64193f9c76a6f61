"""Faults with one OS process per node: a leg controller killed and restarted, the joystick killed."""
import math
import signal
import sys
import time

import pytest
from rclpy.qos import qos_profile_sensor_data

from mecant_msgs.msg import BodyState
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy


def leg(i):
    return [sys.executable, '-m', 'mecant_leg_ctrl.node', '--ros-args', '-p', f'leg_id:={i}',
            '-p', 'use_sim_time:=true', '-p', 'lockstep:=true']


@pytest.fixture
def machine(mecant_processes):
    processes = mecant_processes
    """Six legs, the body and the simulator (forklift scenario, real time) as eight processes."""
    for i in range(1, 7):
        processes.start(f'leg_{i}', leg(i))
    processes.start('body', [sys.executable, '-m', 'mecant_body_ctrl.node', '--ros-args', '-p', 'use_sim_time:=true',
                             '-p', 'lockstep:=true'])
    time.sleep(3.0)
    processes.start('sim', [sys.executable, '-m', 'mecant_sim.node', '--ros-args', '-p', 'scenario:=forklift',
                            '-p', 'lockstep:=true', '-p', 'real_time_factor:=1.0', '-p', 'sim.clock_period:=0.005'])
    return processes


def probe(domain):
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node('fault_probe', context=ctx, parameter_overrides=[Parameter('use_sim_time', value=True)])
    seen = {'support': [], 'att': [], 'deadman': []}
    node.create_subscription(BodyState, 'body/state', lambda m: (
        seen['support'].append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, list(m.support_legs))),
        seen['deadman'].append(bool(m.deadman))), 10)

    def odom(m):
        q = m.pose.pose.orientation
        roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
        pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
        seen['att'].append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, roll, pitch))
    node.create_subscription(Odometry, '/sim/truth/odom', odom, qos_profile_sensor_data)
    from rclpy.experimental import EventsExecutor
    ex = EventsExecutor(context=ctx)
    ex.add_node(node)
    return rclpy, ctx, node, seen, ex


def spin_until(ex, cond, wall):
    end = time.monotonic() + wall
    while time.monotonic() < end and not cond():
        ex.spin_once(timeout_sec=0.05)
    return cond()


def sim_now(seen):
    return seen['att'][-1][0] if seen['att'] else 0.0


def test_killed_leg_controller_is_dropped_and_rejoins(machine):
    rclpy, ctx, node, seen, ex = probe(machine.domain_id)
    try:
        assert spin_until(ex, lambda: seen['support'] and len(seen['support'][-1][1]) == 6 and
                          sim_now(seen) > 2.0, 60), 'graph did not come up'
        machine.stop('leg_4', signal.SIGKILL)
        t_kill = sim_now(seen)
        assert spin_until(ex, lambda: 4 not in seen['support'][-1][1], 10)
        dropped = next(t for t, legs in seen['support'] if t >= t_kill and 4 not in legs)
        assert dropped - t_kill <= 0.2 + 0.05            # noticed within 0.2 s (one body cycle of slack)
        spin_until(ex, lambda: sim_now(seen) > t_kill + 3.0, 20)
        after = [a for a in seen['att'] if a[0] > t_kill]
        assert max(max(abs(r), abs(p)) for _, r, p in after) < math.radians(5.0)
        machine.start('leg_4', leg(4))
        assert spin_until(ex, lambda: 4 in seen['support'][-1][1], 40), 'leg 4 did not rejoin'
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_killed_joystick_counts_as_deadman_released(machine):
    rclpy, ctx, node, seen, ex = probe(machine.domain_id)
    pub = node.create_publisher(Joy, 'joy', 10)
    try:
        assert spin_until(ex, lambda: sim_now(seen) > 1.0, 60)
        end = time.monotonic() + 2.0
        while time.monotonic() < end:            # a joystick holding the enable button
            pub.publish(Joy(axes=[0.0] * 4, buttons=[0, 0, 0, 0, 1]))
            ex.spin_once(timeout_sec=0.05)
        assert seen['deadman'][-1]
        n = len(seen['deadman'])                   # the joystick "dies": nothing more is published
        assert spin_until(ex, lambda: len(seen['deadman']) > n and not seen['deadman'][-1], 5)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)

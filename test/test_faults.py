"""Faults from outside, with one OS process per node and an own rclpy client: a leg controller killed
and restarted, the joystick killed, the body controller killed, rogue commands."""
import math
import signal
import subprocess
import sys
import time

import pytest
from rclpy.qos import qos_profile_sensor_data

from mecant_bringup import analysis as A
from mecant_bringup.graph import record_run
from mecant_bringup.processes import record_processes
from mecant_bringup.runs import load_run
from mecant_leg_ctrl.params import default_path

from diagnostic_msgs.msg import DiagnosticArray
from mecant_msgs.msg import BodyState, LegCommand, LegState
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


# --- from outside, against README's three commands (lockstep, paced to wall time) -------------------

PARAMS = ['--params-file', str(default_path())]


@pytest.fixture
def readme_graph(mecant_processes):
    """The README's three processes: every leg in one, the body, the simulator at real time."""
    p = mecant_processes
    common = ['-p', 'use_sim_time:=true', '-p', 'lockstep:=true', *PARAMS]
    p.start('legs', [sys.executable, '-m', 'mecant_leg_ctrl.node', '--all', '--ros-args', *common])
    p.start('body', [sys.executable, '-m', 'mecant_body_ctrl.node', '--ros-args', *common])
    p.start('sim', [sys.executable, '-m', 'mecant_sim.node', '--ros-args', '-p', 'scenario:=flat', '-p', 'lockstep:=true',
                    *PARAMS])
    return p


def watch(domain):
    """The probe, also keeping the truth pose (t, z, roll, pitch), each leg's latest state and the diagnostics."""
    rclpy, ctx, node, seen, ex = probe(domain)
    seen['pose'], seen['legs'], seen['diag'] = [], {}, []

    def odom(m):
        q = m.pose.pose.orientation
        roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
        pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
        seen['pose'].append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.pose.pose.position.z, roll, pitch))
    node.create_subscription(Odometry, '/sim/truth/odom', odom, qos_profile_sensor_data)
    for i in range(1, 7):
        node.create_subscription(LegState, f'leg_{i}/state', lambda m, i=i: seen['legs'].__setitem__(i, m), 10)
    node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: seen['diag'].extend(
        (s.name, s.level, s.message) for s in m.status), 50)
    return rclpy, ctx, node, seen, ex


def test_a_killed_body_controller_leaves_every_leg_holding_within_20_mm_and_1_degree(readme_graph):
    rclpy, ctx, node, seen, ex = watch(readme_graph.domain_id)
    try:
        assert spin_until(ex, lambda: sim_now(seen) > 4.0, 90), 'graph did not come up'
        readme_graph.stop('body', signal.SIGKILL)
        t_kill = sim_now(seen)
        z0, r0, p0 = [(z, r, p) for s, z, r, p in seen['pose'] if s <= t_kill][-1]
        assert spin_until(ex, lambda: sim_now(seen) > t_kill + 4.0, 60), 'the legs did not go on without the body'
        assert all(seen['legs'][i].fault == LegState.FAULT_STALE_COMMAND and
                   seen['legs'][i].mode == LegCommand.MODE_IDLE for i in range(1, 7))
        after = [(z, r, p) for s, z, r, p in seen['pose'] if s > t_kill]
        assert max(abs(z - z0) for z, _, _ in after) <= 0.020                                  # <= 20 mm
        assert max(max(abs(r - r0), abs(p - p0)) for _, r, p in after) <= math.radians(1.0)   # <= 1 deg
        assert any(n == 'mecant/leg_1' and 'no body command' in msg for n, _, msg in seen['diag'])
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_a_starved_computer_slows_the_paced_graph_says_so_and_leaves_its_result_unchanged(tmp_path):
    run = load_run('support_release')
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(2)]   # both cores busy
    try:
        wall, _, digest = record_processes(run, tmp_path / 'bag', 3.0, real_time_factor=1.0)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert wall > 3.0                                                     # slower than real time ...
    slow = [m for _, name, _, m in A.read_bag(tmp_path / 'bag').diagnostics
            if name == 'mecant/simulator' and 'slower than wanted' in m]
    assert slow, 'the simulator did not say it ran slower than real time'
    assert digest == record_run(run, None, 3.0)[2]                        # ... and the same machine


def test_a_rogue_command_publisher_is_named_and_the_leg_supports_again_once_it_stops(readme_graph):
    from mecant_leg_ctrl.ros_params import lockstep_qos
    rclpy, ctx, node, seen, ex = watch(readme_graph.domain_id)
    pub = node.create_publisher(LegCommand, 'leg_3/command', lockstep_qos())
    try:
        assert spin_until(ex, lambda: sim_now(seen) > 3.0 and 3 in seen['support'][-1][1], 90), 'graph did not come up'
        bad = [dict(mode=LegCommand.MODE_SUPPORT, z=math.nan), dict(mode=9, z=8e3), dict(mode=255, z=8e3),
               dict(mode=LegCommand.MODE_SUPPORT, z=1e9), dict(mode=LegCommand.MODE_SUPPORT, z=0.0)]
        end, k = time.monotonic() + 2.0, 0
        while time.monotonic() < end:                 # 2 s of bad and zero-force commands, stamped now
            b = bad[k % len(bad)]
            c = LegCommand(leg_id=3 if k % 7 else 5, mode=b['mode'])
            c.force.z = b['z']
            t = sim_now(seen)
            c.header.stamp.sec, c.header.stamp.nanosec = int(t), int((t % 1) * 1e9)
            pub.publish(c)
            k += 1
            ex.spin_once(timeout_sec=0.03)
        assert any(n == 'mecant/leg_3' and '2 publishers on /leg_3/command' in m and '/fault_probe' in m
                   for n, _, m in seen['diag'])
        node.destroy_publisher(pub)
        t_stop = sim_now(seen)
        assert spin_until(ex, lambda: sim_now(seen) > t_stop + 1.0 and 3 in seen['support'][-1][1], 60), \
            'leg 3 did not return to the support'
        after = [a for a in seen['att'] if a[0] > 3.0]
        assert max(max(abs(r), abs(p)) for _, r, p in after) < math.radians(5.0)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)

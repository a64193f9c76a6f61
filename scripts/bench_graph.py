#!/usr/bin/env python3
"""Real-time factor, CPU per node and sensor-to-valve latency of the whole graph.

    python scripts/bench_graph.py [--seconds 10] [--scenario flat] [--mode both|one|processes] [--busy-core]
    python scripts/bench_graph.py --view [--seconds 10]
    python scripts/bench_graph.py --hop

The graph runs in lockstep as fast as it goes, in one process (the CPU of
each node is the time spent in its callbacks) and with one OS process per
node (CPU read from /proc); ``--busy-core`` keeps one core busy with a spin
loop meanwhile, as another job on the machine would. In one process it also
counts the messages the subscriptions take per simulated second (of them
``/clock`` and the truth for the digest). Latency: wall time from
a sensor sample leaving the simulator to the arrival of the first valve
command computed after it. The last lines are ``real-time factor, MODE: X``.

``--view``: the cost of the live view (mecant_bringup.view) in the in-process
graph: its real-time factor without the bridge, with the bridge and no
viewer, with a viewer (another process) of the layout's topics and with one
of every channel (each twice, alternating, the better of the two), each
against the first.

``--hop``: the latency of one transport hop between two processes on this
machine, half the round trip of a LegSensors message (the lockstep topics'
QoS) through an echo process, 500 messages at 200 Hz.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np


def wrap_callbacks(node, bucket: dict, served: dict):
    """Accumulate the wall time of every callback of ``node`` into ``bucket[node name]`` and count
    the messages its subscriptions take in ``served[topic]``."""
    name = node.get_name()
    bucket.setdefault(name, 0.0)

    def timed(fn, topic=None):
        def inner(*a, **k):
            t0 = time.perf_counter()
            if topic is not None:
                served[topic] = served.get(topic, 0) + 1
            try:
                return fn(*a, **k)
            finally:
                bucket[name] += time.perf_counter() - t0
        return inner
    for sub in node.subscriptions:
        sub.callback = timed(sub.callback, sub.topic_name)
    for entity in [*node.timers, *node.services]:
        entity.callback = timed(entity.callback)


def in_process(args):
    from mecant_bringup.graph import MachineGraph
    cpu: dict[str, float] = {}
    served: dict[str, int] = {}
    lat: list[float] = []
    with MachineGraph(args.scenario) as g:
        sim = g.sim
        published: list[tuple[float, float]] = []       # (sim time, wall) of sensor samples
        orig_pub, orig_valve = sim.publish_sensors, sim.on_valve

        def pub(stamp):
            published.append((sim.sim.t, time.perf_counter()))
            return orig_pub(stamp)

        def valve(leg, m):
            st = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
            for t_pub, wall in reversed(published[-20:]):
                if t_pub <= st + 1e-9:
                    lat.append(time.perf_counter() - wall)
                    break
            return orig_valve(leg, m)
        sim.publish_sensors = pub
        for s in sim.subscriptions:
            if 'valve_command' in s.topic_name:
                leg = int(s.topic_name.split('_')[1].split('/')[0])
                s.callback = (lambda m, leg=leg: valve(leg, m))
        for n in g.nodes:
            wrap_callbacks(n, cpu, served)
        orig_tick = sim.tick

        def tick():                                      # the physics stepper's timer is created later
            t0 = time.perf_counter()
            try:
                return orig_tick()
            finally:
                cpu['mecant_sim'] += time.perf_counter() - t0
        sim.tick = tick
        g.run(1.0)                                       # warm-up (JIT, discovery)
        for k in cpu:
            cpu[k] = 0.0
        lat.clear()
        served.clear()
        wall = g.run(args.seconds)
    rate = lambda pick: sum(c for t, c in served.items() if pick(t)) / args.seconds  # noqa: E731
    print(f'messages taken by subscriptions: {rate(lambda t: True):.0f} per simulated second '
          f'({rate(lambda t: t == "/clock"):.0f} of them /clock, {rate(lambda t: t.startswith("/sim/truth")):.0f} '
          'truth for the digest)')
    return wall, cpu, lat


def _viewer(url: str, topics, stop) -> None:
    """A Foxglove client in its own process (a viewer is another program, usually another computer)."""
    from mecant_bringup.view import ViewClient
    client = ViewClient(url, topics, keep=False)
    stop.wait()
    client.close()
    print(f'  viewer received {sum(client.counts.values())} messages on {len(client.counts)} channels'
          + (f' ({client.error})' if client.error else ''), flush=True)


def view_cost(args) -> dict[str, float]:
    """Real-time factors of the in-process graph without the view's bridge, with it and no viewer,
    with a viewer of the layout's topics and with one of every channel."""
    import multiprocessing
    import pathlib

    from mecant_bringup.graph import MachineGraph
    from mecant_bringup.view import SCENE_TOPICS, ViewBridge, layout_topics
    from mecant_config import params as P
    layout = sorted(layout_topics(pathlib.Path(__file__).resolve().parents[1] / 'docs' / 'foxglove' / 'mecant.json')
                    | set(SCENE_TOPICS))
    viewers = {'no bridge': False, 'bridge, no viewer': False, 'bridge, a viewer of the layout': layout,
               'bridge, a viewer of every channel': None}
    ctx = multiprocessing.get_context('spawn')
    best: dict[str, float] = {}
    for _ in range(2):
        for label, topics in viewers.items():
            with MachineGraph(args.scenario) as g:
                bridge = proc = None
                stop = ctx.Event()
                if label != 'no bridge':
                    bridge = ViewBridge(g.helper('view'), P.load(), port=0, terrain=g.sim.sim.terrain)
                if topics is not False:
                    proc = ctx.Process(target=_viewer, args=(f'ws://127.0.0.1:{bridge.port}', topics, stop))
                    proc.start()
                try:
                    g.spin_for(3.0)                      # the viewer's start, discovery, subscriptions
                    g.run(1.0)
                    factor = args.seconds / g.run(args.seconds)
                finally:
                    if proc is not None:
                        stop.set()
                        proc.join(10)
                    if bridge is not None:
                        bridge.close()
            best[label] = max(best.get(label, 0.0), factor)
            print(f'  {label}: real-time factor {factor:.2f}', flush=True)
    return best


def proc_cpu(pid: int) -> float:
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def multi_process(args):
    """The graph with one process per node; the probe here (on sim time, served by an EventsExecutor:
    a SingleThreadedExecutor's wait set alone would take a fifth of a core from the graph) reads the
    sensor -> valve latency of leg 1."""
    import bisect

    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.qos import qos_profile_sensor_data

    from mecant_bringup.processes import start_graph, stop_graph
    from mecant_config.timing import stamp_ns
    from mecant_msgs.msg import LegSensors, ValveCommand
    graph, domain = start_graph(args.scenario, args.seconds + 3.0, real_time_factor=0.0, quiet=True)
    names = list(graph)
    procs = list(graph.values())
    rclpy.init(domain_id=domain)
    node = Node('bench_probe', parameter_overrides=[Parameter('use_sim_time', value=True)])
    executor = EventsExecutor()
    executor.add_node(node)
    stamps: list[int] = []                               # sensor samples heard [ns], in order
    heard: list[float] = []                              # and when (wall)
    lat: list[float] = []

    def on_sensors(m):
        stamps.append(stamp_ns(m.header.stamp))
        heard.append(time.perf_counter())

    def on_valve(m):
        k = bisect.bisect_right(stamps, stamp_ns(m.header.stamp))
        if k:
            lat.append(time.perf_counter() - heard[k - 1])
    node.create_subscription(LegSensors, 'leg_1/sensors', on_sensors, qos_profile_sensor_data)
    node.create_subscription(ValveCommand, 'leg_1/valve_command', on_valve, 10)
    clock = lambda: node.get_clock().now().nanoseconds * 1e-9  # noqa: E731
    try:
        deadline = time.monotonic() + 60
        while clock() < 2.0 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        cpu0 = {n: proc_cpu(p.pid) for n, p in zip(names, procs)}
        lat.clear()
        t0, w0 = clock(), time.monotonic()
        while clock() < t0 + args.seconds and time.monotonic() < w0 + 4 * args.seconds + 30:
            executor.spin_once(timeout_sec=0.05)
        sim_s, wall = clock() - t0, time.monotonic() - w0
        cpu = {n: proc_cpu(p.pid) - cpu0[n] for n, p in zip(names, procs)}
    finally:
        stop_graph(graph)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return wall * args.seconds / max(sim_s, 1e-9), cpu, lat


ECHO = """
import sys, rclpy
from rclpy.experimental import EventsExecutor
from mecant_config.ros_params import lockstep_qos
from mecant_msgs.msg import LegSensors
rclpy.init(domain_id=int(sys.argv[1]))
node = rclpy.create_node('hop_echo')
pub = node.create_publisher(LegSensors, 'hop/back', lockstep_qos())
node.create_subscription(LegSensors, 'hop/out', pub.publish, lockstep_qos())
ex = EventsExecutor()
ex.add_node(node)
while rclpy.ok():
    ex.spin_once(timeout_sec=0.1)
"""


def hop_latency(samples: int = 500, period: float = 0.005) -> np.ndarray:
    """One hop between two processes [s]: half the round trip of a LegSensors message (the lockstep
    topics' QoS) through an echo process, one message every ``period`` of wall time."""
    import rclpy
    from rclpy.experimental import EventsExecutor

    from mecant_bringup.testing import lease_domain
    from mecant_config.ros_params import lockstep_qos
    from mecant_msgs.msg import LegSensors
    lease = lease_domain()
    echo = subprocess.Popen([sys.executable, '-c', ECHO, str(lease.domain_id)])
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=lease.domain_id)
    node = rclpy.create_node('hop_probe', context=ctx)
    ex = EventsExecutor(context=ctx)
    ex.add_node(node)
    sent: dict[int, float] = {}
    trip: dict[int, float] = {}
    node.create_subscription(LegSensors, 'hop/back', lambda m: trip.setdefault(
        m.header.stamp.nanosec, time.perf_counter() - sent[m.header.stamp.nanosec]), lockstep_qos())
    pub = node.create_publisher(LegSensors, 'hop/out', lockstep_qos())
    try:
        deadline = time.monotonic() + 30.0
        while not (pub.get_subscription_count() and node.count_publishers('hop/back')) and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        m = LegSensors(leg_id=1, position=[0.1, 0.2, 0.3])
        for k in range(samples + 50):           # the first 50 warm the path up
            m.header.stamp.nanosec = k
            sent[k] = time.perf_counter()
            pub.publish(m)
            end = sent[k] + period
            while time.perf_counter() < end:
                ex.spin_once(timeout_sec=max(0.0, end - time.perf_counter()))
    finally:
        echo.kill()
        echo.wait()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        lease.release()
    return np.array([trip[k] for k in range(50, samples + 50) if k in trip]) / 2.0


def report(mode: str, seconds: float, wall: float, cpu: dict, lat: list) -> float:
    print(f'whole graph, {mode}: {seconds:g} s simulated in {wall:.2f} s wall')
    print('CPU per node [s of CPU per simulated second]:')
    for name, c in sorted(cpu.items(), key=lambda kv: -kv[1]):
        print(f'  {name:22s} {c / seconds:6.3f}')
    if lat:
        lat_ms = np.array(lat) * 1e3
        print(f'sensor sample -> valve command latency: median {np.median(lat_ms):.1f} ms, '
              f'p95 {np.percentile(lat_ms, 95):.1f} ms (wall; {len(lat_ms)} commands)')
    return seconds / wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--scenario', default='flat')
    ap.add_argument('--mode', choices=('both', 'one', 'processes'), default='both')
    ap.add_argument('--busy-core', action='store_true', help='keep one core busy meanwhile')
    ap.add_argument('--view', action='store_true', help='the live view\'s cost instead (in-process graph)')
    ap.add_argument('--hop', action='store_true', help='the latency of one hop between two processes instead')
    args = ap.parse_args()
    if args.view:
        f = view_cost(args)
        base = f['no bridge']
        for label in ('bridge, no viewer', 'bridge, a viewer of the layout', 'bridge, a viewer of every channel'):
            print(f'live view, {label}: real-time factor {f[label]:.2f}, costs {100 * (1 - f[label] / base):.1f} % '
                  f'of the graph\'s {base:.2f} without the bridge')
        return
    hog = subprocess.Popen([sys.executable, '-c', 'while True: pass']) if args.busy_core else None
    factors = {}
    try:
        modes = () if args.hop else ('one', 'processes') if args.mode == 'both' else (args.mode,)
        if args.hop:
            hop = hop_latency() * 1e3
            print(f'one hop between two processes{" (one core busy)" if args.busy_core else ""}: median '
                  f'{np.median(hop):.2f} ms, p95 {np.percentile(hop, 95):.2f} ms, max {hop.max():.2f} ms '
                  f'(half the round trip of {len(hop)} LegSensors)')
        if 'one' in modes:
            factors['one process'] = report('one process', args.seconds, *in_process(args))
        if 'processes' in modes:
            factors['one process per node'] = report('one process per node', args.seconds, *multi_process(args))
    finally:
        if hog is not None:
            hog.kill()
            hog.wait()
    for mode, f in factors.items():
        print(f'real-time factor, {mode}{" (one core busy)" if args.busy_core else ""}: {f:.2f}')


if __name__ == '__main__':
    main()

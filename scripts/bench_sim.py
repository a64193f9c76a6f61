#!/usr/bin/env python3
"""Real-time factor of the simulator node alone, headless.

    python scripts/bench_sim.py [--seconds 10] [--scenario flat]

Runs the node as ``mecant_sim`` does (stepped from its timer in the executor) with
nothing subscribed (publishing still costs serialisation), as fast as it goes, after a breakdown per part measured in
the same run: PyBullet + contacts + hydraulics (the physics step), the
hydraulic model alone, sensor and truth publishing, /clock publishing. The
last line is ``real-time factor: X``.
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.experimental import EventsExecutor

from mecant_config import params as P
from mecant_sim.hydraulics import HydraulicModel
from mecant_sim.node import SimulatorNode, time_msg, spin_until
from mecant_sim.simulation import Simulation


def per_sim_second(fn, calls: int, sim_seconds: float) -> float:
    t0 = time.perf_counter()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - t0) / sim_seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--scenario', default='flat')
    args = ap.parse_args()
    p = P.load()
    d = args.seconds
    steps = int(round(d / p['sim.physics_period']))
    sim = Simulation(p, args.scenario)
    sim.step(10)
    physics = per_sim_second(lambda: sim.step(100), steps // 100, d)
    hyd = HydraulicModel(sim.hydraulics.params)
    hyd.set_state(sim.hydraulics.state.x, 2000.0)
    u, x = np.full(18, 0.05), sim.hydraulics.state.x.copy()
    hydraulics = per_sim_second(lambda: hyd.step(p['sim.physics_period'], u, x, 0.0 * x), steps, d)
    sim.close()

    ctx = Context()
    rclpy.init(context=ctx, domain_id=77)
    node = SimulatorNode(context=ctx, parameter_overrides=[rclpy.parameter.Parameter('scenario', value=args.scenario)])
    executor = EventsExecutor(context=ctx)
    executor.add_node(node)
    stamp = time_msg(10 ** 9)
    samples = int(round(d / p['sim.sensor_period']))
    sensors = per_sim_second(lambda: node.publish_sensors(stamp), samples, d)
    from rosgraph_msgs.msg import Clock
    clock = per_sim_second(lambda: node.clock_pub.publish(Clock(clock=stamp)), int(round(d / p['sim.clock_period'])), d)
    t0 = time.perf_counter()
    spin_until(executor, node.start(d, real_time_factor=0.0))
    wall = time.perf_counter() - t0
    node.destroy_node()
    executor.shutdown()
    rclpy.try_shutdown(context=ctx)
    print(f'per simulated second ({args.scenario}, {d:g} s, physics {1 / p["sim.physics_period"]:.0f} Hz, '
          f'sensors {1 / p["sim.sensor_period"]:.0f} Hz):')
    print(f'  physics step (PyBullet + feet + hydraulics) {physics * 1e3:7.1f} ms')
    print(f'    of which the hydraulic model             {hydraulics * 1e3:7.1f} ms')
    print(f'  sensors + IMU + truth publishing            {sensors * 1e3:7.1f} ms')
    print(f'  /clock publishing                           {clock * 1e3:7.1f} ms')
    print(f'  whole node (incl. executor)                 {wall / d * 1e3:7.1f} ms')
    print(f'real-time factor: {d / wall:.2f}')


if __name__ == '__main__':
    main()

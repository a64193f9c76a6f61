#!/usr/bin/env python3
"""Real-time factor of the simulator node alone, headless.

    python scripts/bench_sim.py [--seconds 10] [--scenario flat] [--repeat 3]

The machine stands: a stand-in for the leg controllers writes every leg's
valves at the servo period (``leg_N/valve_command`` through the node's own
callback), a proportional hold of each actuator at its start position, so
the body stays clear of the ground as it does in a run (left alone, the
valves close and the machine settles on its belly). The node runs as
``mecant_sim`` does (stepped from its timer in the executor) with nothing
subscribed (publishing still costs serialisation), as fast as it goes.
Before it, a breakdown per part: the physics step (PyBullet + feet +
hydraulics), the hydraulic model alone, PyBullet's own stepping, sensor and
truth publishing, /clock publishing. Each figure is the best of
``--repeat`` (this machine's timing is noisy; the best is the cost of the
work). The last line is ``real-time factor: X``.
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.experimental import EventsExecutor
from rosgraph_msgs.msg import Clock

from mecant_config import params as P
from mecant_msgs.msg import ValveCommand
from mecant_sim.hydraulics import HydraulicModel
from mecant_sim.node import SimulatorNode, time_msg, spin_until
from mecant_sim.simulation import Simulation

HOLD_GAIN = 20.0       # [V/m], [V/rad]: the stand-in's hold of each actuator (stable at the 40 ms servo period)


class StandIn:
    """Valve voltages every ``period`` holding each actuator where it started (the legs' place)."""

    def __init__(self, sim: Simulation, period: float):
        self.sim, self.period, self.x0, self.next = sim, period, sim.hydraulics.state.x.copy(), 0.0

    def voltages(self) -> list[np.ndarray] | None:
        """The six legs' voltages when a servo instant is due, else None."""
        if self.sim.t + 1e-9 < self.next:
            return None
        self.next += self.period
        u = np.clip(HOLD_GAIN * (self.x0 - self.sim.hydraulics.state.x), -5.0, 5.0)
        return [u[3 * i:3 * i + 3] for i in range(6)]


def best(fn, calls: int, sim_seconds: float, repeat: int, setup=None) -> float:
    """Wall seconds per simulated second of ``calls`` calls of ``fn``, best of ``repeat``."""
    times = []
    for _ in range(repeat):
        if setup is not None:
            setup()
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - t0) / sim_seconds)
    return min(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--scenario', default='flat')
    ap.add_argument('--repeat', type=int, default=3)
    args = ap.parse_args()
    p = P.load()
    d, dt, servo = args.seconds, p['sim.physics_period'], p['leg_control.servo_period']
    steps = int(round(d / dt))
    sim = Simulation(p, args.scenario)

    def held_steps():
        u = stand_in.voltages()
        if u is not None:
            for leg in range(1, 7):
                sim.set_valves(leg, u[leg - 1])
        sim.step(1)

    def fresh():
        nonlocal stand_in
        sim.reset()
        stand_in = StandIn(sim, servo)
    stand_in = None
    physics = best(held_steps, steps, d, args.repeat, fresh)
    fresh()
    sim.step(1)                        # the belly test as in a run
    bullet = best(sim.bc.stepSimulation, steps // 10, d / 10, args.repeat)
    hyd = HydraulicModel(sim.hydraulics.params)
    hyd.set_state(sim.hydraulics.state.x, 2000.0)
    u, x = np.full(18, 0.05), sim.hydraulics.state.x.copy()
    hydraulics = best(lambda: hyd.step(dt, u, x, 0.0 * x), steps, d, args.repeat)
    sim.close()

    ctx = Context()
    rclpy.init(context=ctx, domain_id=77)
    node = SimulatorNode(context=ctx, parameter_overrides=[rclpy.parameter.Parameter('scenario', value=args.scenario)])
    executor = EventsExecutor(context=ctx)
    executor.add_node(node)
    stamp = time_msg(10 ** 9)
    samples = int(round(d / p['sim.sensor_period']))
    sensors = best(lambda: node.publish_sensors(stamp), samples, d, args.repeat)
    tick = Clock(clock=stamp)
    clock = best(lambda: node.clock_pub.publish(tick), int(round(d / p['sim.clock_period'])), d, args.repeat)
    walls = []
    for _ in range(args.repeat):
        node.sim.reset()
        legs = StandIn(node.sim, servo)

        def command(_t, legs=legs):
            u = legs.voltages()
            for leg in range(1, 7) if u is not None else ():
                node.on_valve(leg, ValveCommand(leg_id=leg, voltage=u[leg - 1].tolist()))
        node.on_sample = command
        t0 = time.perf_counter()
        spin_until(executor, node.start(d, real_time_factor=0.0))
        walls.append(time.perf_counter() - t0)
    wall = min(walls)
    standing = node.sim.truth().altitude > p['machine.belly_altitude'] + 0.05
    node.destroy_node()
    executor.shutdown()
    rclpy.try_shutdown(context=ctx)
    print(f'per simulated second ({args.scenario}, standing, {d:g} s, physics {1 / dt:.0f} Hz, '
          f'sensors {1 / p["sim.sensor_period"]:.0f} Hz, best of {args.repeat}):')
    print(f'  physics step (PyBullet + feet + hydraulics) {physics * 1e3:7.1f} ms')
    print(f'    of which PyBullet stepping                {bullet * 1e3:7.1f} ms')
    print(f'    of which the hydraulic model              {hydraulics * 1e3:7.1f} ms')
    print(f'  sensors + IMU + truth publishing            {sensors * 1e3:7.1f} ms')
    print(f'  /clock publishing                           {clock * 1e3:7.1f} ms')
    print(f'  whole node (incl. executor)                 {wall / d * 1e3:7.1f} ms'
          + ('' if standing else '   (the machine fell onto its belly: not a standing run)'))
    print(f'real-time factor: {d / wall:.2f}')


if __name__ == '__main__':
    main()

"""Six leg servos against the simulation without ROS: the same code paths, lock-step and fast.

Tests and scripts use :func:`run_legs` to check physics and leg control
together deterministically (no DDS timing): sensors every ``sim.sensor_period``,
every leg's servo every ``leg_control.servo_period``, its valve voltages
written to the simulation exactly as the leg node would.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from mecant_leg_ctrl.leg import Command, LegController, Reading, Status

from .simulation import Simulation

__all__ = ['OfflineLegs']


class OfflineLegs:
    """Six :class:`LegController` wired to a :class:`Simulation`."""

    def __init__(self, sim: Simulation, p: dict | None = None):
        self.sim = sim
        p = p or sim.p
        self.legs = [LegController(p, i) for i in range(1, 7)]
        self.readings: list[list[Reading]] = [[] for _ in range(6)]
        self.status: list[Status | None] = [None] * 6
        self.per_sample = int(round(p['sim.sensor_period'] / sim.dt))
        self.per_tick = max(1, int(round(p['sim.clock_period'] / sim.dt)))
        self.per_servo = int(round(p['leg_control.servo_period'] / p['sim.sensor_period']))
        self.samples = 0

    def run(self, seconds: float, command: Callable[[float, int], Command | None],
            each_sample: Callable[[float], None] | None = None,
            each_tick: Callable[[float], None] | None = None) -> None:
        """Advance ``seconds``; ``command(t, leg_id)`` gives each leg's command at its servo instant.

        ``each_sample(t)`` follows every sensor sample (after the servos),
        ``each_tick(t)`` every ``sim.clock_period`` (after ``each_sample`` at a
        sample): a controller on a clock of its own, as the body's.
        """
        calls = max(1, self.per_sample // self.per_tick) if each_tick else 1   # per sample: one per clock tick
        ticks = [self.per_tick] * (calls - 1) + [self.per_sample - self.per_tick * (calls - 1)]   # physics steps each
        for _ in range(int(round(seconds / (self.per_sample * self.sim.dt)))):
            for steps in ticks[:-1]:
                self.sim.step(steps)
                each_tick(self.sim.t)
            self.sim.step(ticks[-1])
            t = self.sim.t
            for i, s in enumerate(self.sim.sensors()):
                r = Reading(t, s.position, s.velocity, s.pressure_a, s.pressure_b, s.supply)
                self.readings[i] = [*self.readings[i][-1:], r]
            self.samples += 1
            if self.samples % self.per_servo == 0:
                for i, leg in enumerate(self.legs):
                    now, earlier = self.readings[i][-1], self.readings[i][0]
                    u, self.status[i] = leg.step(t, now, command(t, i + 1), earlier)
                    self.sim.set_valves(i + 1, u)
            if each_sample is not None:
                each_sample(t)
            if each_tick is not None:
                each_tick(t)


def support_command(p: dict, share: float | None = None) -> Callable[[float, int], Command]:
    """Every leg in support mode carrying ``share`` [N] (default: the weight / 6)."""
    weight = p['machine.mass'] * p['machine.gravity']
    fz = weight / 6.0 if share is None else share
    return lambda t, leg: Command(t, leg, 1, np.array([0.0, 0.0, fz]))

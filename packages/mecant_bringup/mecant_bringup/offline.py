"""The whole control stack against the simulation without ROS: same code, lock-step, deterministic.

:class:`OfflineMachine` wires :class:`mecant_body_ctrl.controller.BodyController`
and six :class:`mecant_leg_ctrl.leg.LegController` to a
:class:`mecant_sim.simulation.Simulation` at their own rates (sensors 100 Hz,
leg servos 25 Hz, body 30 Hz with rules every 160 ms), passing exactly what
the messages carry. Use it for parameter studies and tuning, where DDS timing
would only add noise; the ROS graph (:mod:`mecant_bringup.graph`) runs the
same modules.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from mecant_body_ctrl.controller import BodyController, LegInput, Operator, leg_commands
from mecant_leg_ctrl.leg import Command
from mecant_sim.offline import OfflineLegs
from mecant_sim.simulation import Simulation

__all__ = ['OfflineMachine']


class OfflineMachine:
    """Body controller + six leg servos + simulation, stepped together."""

    def __init__(self, p: dict, scenario='flat', seed: int = 0):
        self.p = p
        self.sim = Simulation(p, scenario, seed)
        self.legs = OfflineLegs(self.sim, p)
        self.body = BodyController(p)
        self.operator = Operator()
        self.commands: dict[int, Command] = {}
        self.out = None
        self._next_body = 0.0
        self._imu = None

    def _body_step(self, t: float):
        legs = {}
        for i, st in enumerate(self.legs.status, start=1):
            if st is not None and st.fault != 1:
                legs[i] = LegInput(st.foot_position, st.joints, t, st.contact, st.fault, st.foot_force)
        imu = self._imu
        if imu is None or not legs:
            return
        out = self.body.step(t, legs, imu.roll, imu.pitch, imu.rate, self.operator)
        self.out = out
        for i, (mode, force, position) in leg_commands(out, self.body.leg_mode,
                                                       self.p['body_control.ground_search_force']).items():
            self.commands[i] = Command(t, i, mode, force, position)

    def command(self, t: float, leg: int) -> Command | None:
        return self.commands.get(leg)

    def run(self, seconds: float, each_sample: Callable[[float], None] | None = None):
        period = self.p['body_control.period']

        def sample(t):
            self._imu = self.sim.imu(self.p['sim.sensor_period'])
            if t >= self._next_body - 1e-9:
                self._body_step(t)
                self._next_body = t + period
            if each_sample is not None:
                each_sample(t)
        self.legs.run(seconds, self.command, sample)

    def close(self):
        self.sim.close()

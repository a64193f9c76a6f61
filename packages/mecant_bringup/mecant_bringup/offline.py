"""The whole control stack against the simulation without ROS: same code, lock-step, deterministic.

:class:`OfflineMachine` wires :class:`mecant_body_ctrl.controller.BodyController`
and six :class:`mecant_leg_ctrl.leg.LegController` to a
:class:`mecant_sim.simulation.Simulation` at their own rates (sensors 100 Hz,
leg servos 25 Hz on every 4th sample, body every 33 ms on its own clock
with rules every 160 ms), passing exactly what the messages carry, with the
timing of the lockstep graph: a leg's servo uses the sensors of its instant
and the last body command; the body uses the last sample and leg states.
Use it for parameter studies and tuning, where DDS timing would only add
noise; the ROS graph (:mod:`mecant_bringup.graph`) runs the same modules.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from mecant_body_ctrl.controller import BodyController, LegInput, Operator, leg_commands
from mecant_body_ctrl.gait import SHIFT, smooth
from mecant_leg_ctrl.leg import MODE_SWING, Command
from mecant_sim.offline import OfflineLegs
from mecant_sim.simulation import Simulation

__all__ = ['OfflineMachine', 'swing_transfer', 'transfer_time', 'OLD_SWING']

#: The position servo before issue 7's touch-down work, the baseline of :func:`swing_transfer`: P and
#: rate damping on the rotary, no speed feedforward nor pressure feedback, and the cylinders' lumped
#: hose compliance on the rotary motor too.
OLD_SWING = {'leg_control.swing_gain': [40.0, 100.0, 40.0], 'leg_control.swing_damping': [0.0, 0.0, 60.0],
             'leg_control.position_feedforward': [0.0, 0.0, 0.0],
             'leg_control.swing_pressure_feedback': [0.0, 0.0, 0.0], 'hydraulics.hose_compliance': [2e-12, 2e-12, 2e-12]}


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
        """Advance ``seconds``; ``each_sample(t)`` after every sensor sample.

        The body runs on its own 33 ms grid, like its timer in the graph,
        not on the servos' 40 ms: aligned with them (the first sample after
        each due time, as this did before) it ran at 25 Hz on leg states of
        that very instant, and the offline decomposed walk_soft maxima were
        0.28-0.36 where the graph's are 0.34-0.57 (0.30-0.50 on its own grid).
        """
        period = self.p['body_control.period']

        def sample(t):
            self._imu = self.sim.imu(self.p['sim.sensor_period'])
            if each_sample is not None:
                each_sample(t)

        def tick(t):
            if t >= self._next_body - 1e-9:
                self._body_step(t)
                while self._next_body <= t + 1e-9:
                    self._next_body += period
        self.legs.run(seconds, self.command, sample, tick)

    def close(self):
        self.sim.close()


def transfer_time(p: dict) -> float:
    """The gait's transfer time [s]: the ``SHIFT`` part of ``gait.swing_time``."""
    return (SHIFT[1] - SHIFT[0]) * p['gait.swing_time']


def swing_transfer(p: dict, leg: int = 3, distance: float = 0.45, duration: float | None = None,
                   window: tuple[float, float] = (0.1, 0.4)) -> dict:
    """A swing's transfer: ``leg`` lifted (``body/lift_legs``), its foot then moved ``distance``
    [m] along the body's x axis in ``duration`` [s] (a smooth step; default the gait's
    :func:`transfer_time`), the others supporting.

    Forward walking turns MECANT I's legs about their rotary axes, whose leg
    inertia on the oil of the motor and its hoses is a ~1 Hz mode: the
    experiment behind the position-mode servo (docs/WALKING.md). Returns the
    foot's largest speed over the ground (``residual_speed``, m/s) and its
    largest distance from the goal (``error``, m) in ``window`` after the
    transfer, when the gait sets the foot down, and the recorded ``t`` [s from
    the transfer's start], ``x`` (foot from its start, body frame), ``x_world``.
    """
    duration = transfer_time(p) if duration is None else duration
    m = OfflineMachine(p, 'flat')
    rec = []
    try:
        m.run(2.0)
        m.body.lift_legs([leg], {i: s.foot_position for i, s in enumerate(m.legs.status, start=1)})
        m.run(2.0)
        start = m.legs.status[leg - 1].foot_position.copy()
        t0 = m.sim.t + 0.1
        body_command = m.command

        def command(t, i):
            if i != leg:
                return body_command(t, i)
            return Command(t, leg, MODE_SWING, np.zeros(3),
                           start + [distance * smooth((t - t0) / duration), 0.0, 0.0])

        m.command = command
        m.run(duration + window[1] + 0.3, lambda t: rec.append(
            (t - t0, m.legs.status[leg - 1].foot_position[0] - start[0], m.sim.truth().foot_position[leg - 1][0])))
    finally:
        m.close()
    t, x, xw = (np.array(c) for c in zip(*rec))
    after = (t >= duration + window[0]) & (t <= duration + window[1])
    speed = np.gradient(xw, t)
    return {'t': t, 'x': x, 'x_world': xw, 'residual_speed': float(np.max(np.abs(speed[after]))),
            'error': float(np.max(np.abs(x[after] - distance)))}

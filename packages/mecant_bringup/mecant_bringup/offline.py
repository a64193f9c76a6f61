"""The whole control stack against the simulation without ROS: the graph's computation, without the transport.

:class:`OfflineMachine` wires :class:`mecant_body_ctrl.controller.BodyController`
and six :class:`mecant_leg_ctrl.leg.LegController` to a
:class:`mecant_sim.simulation.Simulation` through the same lockstep rules as
the nodes (:class:`~mecant_leg_ctrl.lockstep.LegLockstep`,
:class:`~mecant_body_ctrl.lockstep.BodyLockstep`,
:class:`~mecant_sim.lockstep.ValveLockstep`), passing exactly the values the
messages carry and converting them with the nodes' own functions. Given a
run file it plays it as :class:`mecant_bringup.driver.RunDriver` does, so a
run's truth digest (:attr:`OfflineMachine.digest`) is bit for bit the one of
the graph in one process or in one process per node
(``scripts/check_repeatable.py``), several times faster.
"""
from __future__ import annotations

from types import SimpleNamespace
from typing import Callable

import numpy as np

from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_body_ctrl.errors import RejectedInput
from mecant_body_ctrl.gait import SHIFT, smooth
from mecant_body_ctrl.inputs import attitude_from_quaternion, leg_input, operator_from_joy
from mecant_body_ctrl.lockstep import BodyLockstep
from mecant_leg_ctrl.leg import MODE_SWING, Command, LegController, Reading, Status, as_finite
from mecant_leg_ctrl.lockstep import LegLockstep
from mecant_config.timing import grids, to_ns, to_s
from mecant_sim.lockstep import ValveLockstep
from mecant_sim.simulation import Simulation, quaternion_from_roll_pitch

from .analysis import Series, roll_pitch
from .digest import TruthDigest
from .runs import MODES, Run, RunScript, describe

__all__ = ['OfflineMachine', 'SeriesLog', 'play', 'swing_transfer', 'transfer_time', 'BASELINE_SWING']

#: A simpler position servo, the baseline of :func:`swing_transfer`: P and rate damping on the rotary, no
#: speed feedforward nor pressure feedback, and the cylinders' lumped hose compliance on the rotary motor too.
BASELINE_SWING = {'leg_control.swing_gain': [40.0, 100.0, 40.0], 'leg_control.swing_damping': [0.0, 0.0, 60.0],
             'leg_control.position_feedforward': [0.0, 0.0, 0.0],
             'leg_control.swing_pressure_feedback': [0.0, 0.0, 0.0], 'hydraulics.hose_compliance': [2e-12, 2e-12, 2e-12]}

JOY_MAP = {'axis_vx': 1, 'axis_vy': 0, 'axis_wz': 3, 'enable_button': 4}   # the body node's defaults


class SeriesLog:
    """What a bag of the graph's run gives :mod:`mecant_bringup.analysis` (an
    :class:`~mecant_bringup.analysis.Series`), gathered offline: every value the
    messages would carry, at the stamp they would carry (a bag holds receive times,
    a few milliseconds later in the lockstep graph)."""

    def __init__(self):
        self._truth: list[tuple] = []
        self._body: list[tuple] = []
        self._wrench: list[tuple] = []
        self._legs: dict[int, list[tuple]] = {i: [] for i in range(1, 7)}
        self._cmds: dict[int, list[tuple]] = {i: [] for i in range(1, 7)}

    def truth(self, t: float, tr) -> None:
        """/sim/truth/odom, /sim/truth/leg_N/foot_force and /sim/truth/sinkage of one sample."""
        q = SimpleNamespace(**dict(zip('xyzw', map(float, tr.orientation))))    # as the odometry message has it
        self._truth.append((t, tr.position.copy(), roll_pitch(q), tr.foot_force.copy(), tr.sinkage.copy()))

    def leg(self, i: int, t: float, st: Status) -> None:
        """leg_N/state."""
        self._legs[i].append((t, *(as_finite(v).copy() for v in (st.foot_force, st.joints, st.actuator_force,
                                                                      st.foot_position))))

    def body(self, t: float, cycle, altitude_ref: float, deadman: bool) -> None:
        """body/state, body/wrench_reference and the leg commands of one body cycle."""
        out = cycle.out
        self._body.append((t, altitude_ref, deadman, list(out.support) if out is not None else []))
        if out is not None:
            self._wrench.append((t, np.asarray(out.wrench, float).copy()))
        for i, (_, force, _, _) in cycle.commands.items():
            self._cmds[i].append((t, np.array(force, float)))

    def series(self, until: float = float('inf')) -> Series:
        """The gathered run as a bag of a run of ``until`` [s] holds it: the truth up to that instant,
        the controllers' outputs before it (those of the last instant come after the run's end)."""
        s = Series()
        truth = [r for r in self._truth if r[0] <= until + 1e-9]
        keep = lambda rows: [r for r in rows if r[0] < until - 1e-9]   # noqa: E731
        body, wrench = keep(self._body), keep(self._wrench)
        if truth:
            s.t = np.array([r[0] for r in truth])
            pos = np.array([r[1] for r in truth])
            s.altitude, s.xy = pos[:, 2], pos[:, :2]
            rp = np.array([r[2] for r in truth])
            s.roll, s.pitch = rp[:, 0], rp[:, 1]
            feet = np.array([r[3] for r in truth])
            for i in range(1, 7):
                s.true_t[i], s.true[i] = s.t, feet[:, i - 1]
            s.sink_t, s.sinkage = s.t, np.array([r[4] for r in truth])
        if body:
            s.body_t = np.array([r[0] for r in body])
            s.altitude_ref = np.array([r[1] for r in body])
            s.deadman = np.array([r[2] for r in body])
            s.support = [r[3] for r in body]
        if wrench:
            s.wrench_t = np.array([r[0] for r in wrench])
            s.wrench = np.array([r[1] for r in wrench])
        for i in range(1, 7):
            if rows := keep(self._legs[i]):
                s.leg_t[i] = np.array([r[0] for r in rows])
                s.leg_est[i], s.leg_joints[i], s.leg_act[i], s.leg_foot[i] = (np.array([r[k] for r in rows])
                                                                              for k in range(1, 5))
            if rows := keep(self._cmds[i]):
                s.cmd_t[i] = np.array([r[0] for r in rows])
                s.cmd[i] = np.array([r[1] for r in rows])
        return s


class OfflineMachine:
    """Body controller + six leg servos + simulation, stepped together in lockstep.

    Without a ``run`` the operator is :attr:`operator` (set it directly) and
    the body's services are its methods (``m.body.set_mode('walk')``).
    ``override(t, leg)`` may replace a leg's command (a Command, or None to
    keep the body's).
    """

    def __init__(self, p: dict, scenario='flat', seed: int = 0, run: Run | None = None):
        self.p = p
        self.sim = Simulation(p, scenario, seed)
        self.legs = [LegController(p, i) for i in range(1, 7)]
        self.status: list[Status | None] = [None] * 6
        self.schedules = [LegLockstep(p, i) for i in range(1, 7)]
        self.body = BodyController(p)
        self.body_schedule = BodyLockstep(p, operator=run is not None)
        self.valves = ValveLockstep(p)
        self.sample = grids(p)['sample']
        self.script = RunScript(run) if run is not None else None
        self.operator = Operator()
        self.override: Callable[[float, int], Command | None] | None = None
        self.out = None
        self.body_legs: dict[int, LegInput] = {}
        self.log: list[str] = []
        self.digest = TruthDigest()
        self.series: SeriesLog | None = None     # set one to gather the run for the analysis

    def run(self, seconds: float, each_sample: Callable[[float], None] | None = None) -> None:
        """Advance ``seconds``; ``each_sample(t)`` after every sensor sample."""
        end = self.sim.t_ns + to_ns(seconds)
        while self.sim.t_ns < end:
            t = self.sim.t_ns
            if self.sample.index(t):
                self._sample(t)
                if each_sample is not None:
                    each_sample(self.sim.t)
            due = self.valves.due(t)
            assert due is not None, f'offline lockstep: no valve command of {self.valves.waiting_for} at {t} ns'
            for leg, u in due:
                self.sim.set_valves(leg, u)
            self.sim.step(1)

    def _sample(self, t: int) -> None:
        """What the simulator node publishes at a sample, the operator's actions, then every
        controller instant whose inputs are there."""
        for i, s in enumerate(self.sim.sensors(), start=1):
            self.schedules[i - 1].put_reading(t, Reading(to_s(t), s.position, s.velocity, s.pressure_a,
                                                         s.pressure_b, float(s.supply)))
        imu = self.sim.imu(self.p['sim.sensor_period'])
        self.body_schedule.put_imu(t, (*attitude_from_quaternion(*quaternion_from_roll_pitch(imu.roll, imu.pitch)),
                                       np.array(imu.rate.tolist()), np.array(imu.specific_force.tolist())))
        truth = self.sim.truth()
        self.digest.add_truth(t, truth)
        if self.series is not None:
            self.series.truth(to_s(t), truth)
        if self.script is not None:
            self._operator(t)
        while self._legs() + self._body():
            pass

    def _operator(self, t: int) -> None:
        for e in self.script.actions(to_s(t)):
            self.log.append(self._apply(e))
        axes, buttons = self.script.joy(to_s(t))
        try:
            op = operator_from_joy(axes, buttons, JOY_MAP, self.p['body_control.max_speed'],
                                   self.p['body_control.max_rate'])
        except RejectedInput:
            op = None
        self.body_schedule.put_joy(t, op)

    def _apply(self, e: dict) -> str:
        """One event, as the node's service would answer it."""
        what = describe(e) if e['t'] > 0 or 'mode' not in e else f'mode {e["mode"]}'
        try:
            if 'altitude' in e:
                self.body.set_altitude(float(e['altitude']))
                msg = f'altitude reference {float(e["altitude"]):.3f} m'
            elif 'mode' in e:
                self.body.set_mode(MODES[MODES.index(e['mode'])])
                msg = f'mode {self.body.mode}'
            elif 'lift' in e:
                msg = self.body.lift_legs([int(i) for i in e['lift']], {i: s.foot for i, s in self.body_legs.items()})
            elif 'release_support' in e:
                msg = f'released support {self.sim.release_support(int(e["release_support"]))!r}'
            elif 'soil' in e:
                self.sim.set_soil(e['soil']['patch'], float(e['soil']['value']))
                msg = f'soil {e["soil"]["patch"]!r} stiffness x{float(e["soil"]["value"]):g}'
            else:
                push = e['push']
                self.sim.apply_push([float(v) for v in push['force']],
                                    [float(v) for v in push.get('offset', [0, 0, 0])], float(push['duration']))
                msg = 'push'
            return f'{what}: ok {msg}'
        except (ValueError, KeyError) as exc:
            return f'{what}: refused {exc}'

    def _legs(self) -> int:
        done = 0
        for i, (leg, schedule) in enumerate(zip(self.legs, self.schedules), start=1):
            while (ready := schedule.next()) is not None:
                s, reading, earlier, command = ready
                own = self.override(to_s(s), i) if self.override is not None else None
                u, st = leg.step(to_s(s), reading, own or command, earlier)
                self.status[i - 1] = st
                self.valves.put(i, s, u.tolist())
                if self.series is not None:
                    self.series.leg(i, to_s(s), st)
                try:
                    state = leg_input(i, as_finite(st.foot_position), as_finite(st.joints), to_s(s),
                                      st.contact, st.fault, as_finite(st.foot_force))
                except RejectedInput:
                    state = None
                self.body_schedule.put_leg(i, s, state)
                done += 1
        return done

    def _body(self) -> int:
        done = 0
        while (ready := self.body_schedule.next()) is not None:
            b, legs, attitude, operator = ready
            self.body_legs = legs
            op = operator if self.script is not None else self.operator
            cycle = self.body.cycle(to_s(b), legs, attitude, op)
            if cycle.out is not None:
                self.out = cycle.out
            if self.series is not None:
                self.series.body(to_s(b), cycle, self.body.altitude_ref, bool(op is not None and op.deadman))
            for i, (mode, force, position, velocity) in cycle.commands.items():
                self.schedules[i - 1].put_command(b, Command(to_s(b), i, int(mode), np.array(force, float),
                                                             np.array(position, float), np.array(velocity, float)))
            done += 1
        return done

    def close(self):
        self.sim.close()


def play(run: Run, duration: float, *, seed: int = 0, overrides: dict | None = None, scenario=None,
         series: bool = False) -> tuple[str, Series | None]:
    """Play ``run`` for ``duration`` s with ``seed`` (noise and transport jitter) and parameter
    ``overrides`` on ``scenario`` (default: the run's): its truth digest, as the graph's, and with
    ``series`` what the run's bag would give the analysis."""
    from mecant_config import params as P
    m = OfflineMachine(P.load(overrides={**(overrides or {}), 'transport.seed': seed}),
                       run.scenario if scenario is None else scenario, seed, run=run)
    m.series = SeriesLog() if series else None
    try:
        m.run(duration + 0.011)           # the samples of ``duration`` are all out
    finally:
        m.close()
    return m.digest.hexdigest(to_ns(duration)), m.series.series(duration) if series else None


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
        m.body.lift_legs([leg], {i: s.foot_position for i, s in enumerate(m.status, start=1)})
        m.run(2.0)
        start = m.status[leg - 1].foot_position.copy()
        t0 = m.sim.t + 0.1

        def command(t, i):
            if i != leg:
                return None
            return Command(t, leg, MODE_SWING, np.zeros(3),
                           start + [distance * smooth((t - t0) / duration), 0.0, 0.0])

        m.override = command
        m.run(duration + window[1] + 0.3, lambda t: rec.append(
            (t - t0, m.status[leg - 1].foot_position[0] - start[0], m.sim.truth().foot_position[leg - 1][0])))
    finally:
        m.close()
    t, x, xw = (np.array(c) for c in zip(*rec))
    after = (t >= duration + window[0]) & (t <= duration + window[1])
    speed = np.gradient(xw, t)
    return {'t': t, 'x': x, 'x_world': xw, 'residual_speed': float(np.max(np.abs(speed[after]))),
            'error': float(np.max(np.abs(x[after] - distance)))}

"""One leg's servo: modes, input checks, force and position loops (thesis 5.3-5.4, 6.2).

:class:`LegController` is what the leg computer of 1.2.2 did every 40 ms:
read potentiometers and chamber pressures, estimate the actuator forces
(Eq. 72), turn the commanded foot force into actuator forces (J^T, Eq.
12-16), add the friction feedforward (5.4) and run the force controller of
5.3 with the voltage that moves the leg at the commanded foot velocity; or,
in the position modes, a rate-limited position loop. Bad or stale input
never reaches the valves: the leg holds its position (or, without sensors,
closes its valves) and says why. Pure numpy, no ROS.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from mecant_config import kinematics as K
from .force_control import estimate_force, make_controller, make_feedforward

__all__ = ['LegController', 'Reading', 'Command', 'Status', 'as_finite', 'MODE_IDLE', 'MODE_SUPPORT', 'MODE_DECOMPOSED',
           'MODE_POSITION', 'MODE_SWING', 'FAULT_NONE', 'FAULT_STALE_SENSORS', 'FAULT_STALE_COMMAND', 'FAULT_BAD_INPUT',
           'FAULT_UNREACHABLE']

# Same numbers as mecant_msgs LegCommand.MODE_* and LegState.FAULT_* (checked by the tests).
MODE_IDLE, MODE_SUPPORT, MODE_DECOMPOSED, MODE_POSITION, MODE_SWING = 0, 1, 2, 3, 4
POSITION_MODES = (MODE_DECOMPOSED, MODE_POSITION, MODE_SWING)   # the command's position is used
POSITION_CONTROL = (MODE_POSITION, MODE_SWING)                  # every actuator on the position loop
FAULT_NONE, FAULT_STALE_SENSORS, FAULT_STALE_COMMAND, FAULT_BAD_INPUT, FAULT_UNREACHABLE = 0, 1, 2, 3, 4
MAX_FOOT_FORCE = 1.0e5     # [N] a commanded foot force above this is a bad command
MAX_SPEED = 5.0            # [m/s, rad/s] a sensed actuator speed (or a commanded foot speed) above this is bad
STROKE_TOLERANCE = np.array([0.01, 0.01, 0.05])   # [m, m, rad] a sensed position this far beyond its stroke is bad
MIN_PRESSURE = -3.0e5      # [Pa] gauge: vacuum (-1 bar) plus sensor noise and ripple; below is a broken sensor


@dataclass(frozen=True)
class Reading:
    """LegSensors as numbers: stamp [s], arrays of 3 in actuator order."""

    stamp: float
    position: np.ndarray
    velocity: np.ndarray
    pa: np.ndarray
    pb: np.ndarray
    supply: float


@dataclass(frozen=True)
class Command:
    """LegCommand as numbers: force, position and foot velocity in the body frame."""

    stamp: float
    leg_id: int
    mode: int
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))


@dataclass
class Status:
    """What LegState reports."""

    mode: int = MODE_IDLE
    foot_position: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    foot_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    actuator_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    joints: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    contact: bool = False
    saturated: np.ndarray = field(default_factory=lambda: np.zeros(3, bool))
    end_of_stroke_near: bool = False
    fault: int = FAULT_NONE
    reason: str = ''


def as_finite(values) -> np.ndarray:
    """``values`` with NaN as 0 and +-inf as the largest floats, as ``numpy.nan_to_num`` gives them
    (a status field is NaN where the leg cannot tell), at the cost of one test when all are finite."""
    a = np.asarray(values, float)
    return a if np.isfinite(a).all() else np.nan_to_num(a)


def _bad(name: str, values) -> str | None:
    values = np.atleast_1d(np.asarray(values, float))
    return None if np.all(np.isfinite(values)) else f'{name} is not finite: {values.tolist()}'


class LegController:
    """The servo of leg ``leg_id`` (1..6); call :meth:`step` every servo interval."""

    def __init__(self, p: dict, leg_id: int):
        if leg_id not in range(1, 7):
            raise ValueError(f'leg_id: {leg_id} is not a leg of MECANT I (1..6)')
        self.leg_id = leg_id
        i = 3 * (leg_id - 1)
        self.hip = np.asarray(p['machine.hip_positions'][i:i + 3], float)
        outward = np.asarray(p['machine.nominal_feet'][i:i + 3], float) - self.hip
        self.centre = math.atan2(outward[1], outward[0])
        self.geo = K.LegGeometry.from_params(p)
        half = p['leg.alpha_half_range']
        self.lo = np.array([self.geo.s_r_range[0], self.geo.s_v_range[0], self.centre - half])
        self.hi = np.array([self.geo.s_r_range[1], self.geo.s_v_range[1], self.centre + half])
        self.area_a = np.array([*p['hydraulics.area_a'], p['hydraulics.rot_displacement']])
        self.area_b = np.array([*p['hydraulics.area_b'], p['hydraulics.rot_displacement']])
        self.max_pressure = p['hydraulics.max_pressure']
        self.limit = p['hydraulics.voltage_limit']
        self.dt = p['leg_control.servo_period']
        self.margin = p['leg.end_of_stroke_margin']
        self.contact_force = p['leg_control.contact_force']
        self.touching_force = 0.5 * self.contact_force   # below: contact off; above, a swing is touching down
        self.k_leg = np.asarray(p['hydraulics.leg_stiffness'], float)
        self.kx = np.asarray(p['leg_control.position_gain'], float)
        self.kx_swing = np.asarray(p['leg_control.swing_gain'], float)
        self.kv = np.asarray(p['leg_control.position_damping'], float)
        self.kv_swing = np.asarray(p['leg_control.swing_damping'], float)
        self.kff = np.asarray(p['leg_control.position_feedforward'], float)
        self.kff_support = np.asarray(p['leg_control.support_feedforward'], float)
        self.kp_swing = np.asarray(p['leg_control.swing_pressure_feedback'], float)
        self.kp_hold = np.asarray(p['leg_control.hold_pressure_feedback'], float)
        self.tp_swing = p['leg_control.swing_pressure_time']
        self.guard_ratio = p['leg_control.friction_guard_ratio']
        self.guard_gain = np.asarray(p['leg_control.friction_guard_gain'], float)
        self._slow_force: np.ndarray | None = None   # low-passed actuator force of the pressure feedback
        self.speed = np.asarray(p['leg_control.position_speed'], float)
        self.braking = np.asarray(p['leg_control.position_braking'], float)
        self._goal: np.ndarray | None = None      # the last goal of the position loop
        self.p = p
        self.controller = make_controller(p['leg_control.controller'], p)
        self.feedforward = make_feedforward(p)
        self.use_feedforward = p['leg_control.friction_feedforward']
        self.voltage = np.zeros(3)
        self.mode = MODE_IDLE
        self.hold: np.ndarray | None = None     # joints held in IDLE / faults
        self.target: np.ndarray | None = None   # rate-limited position reference
        self.nominal: np.ndarray | None = None  # x_ref of the compliance/hybrid controllers
        self.contact = False

    # -- configuration ------------------------------------------------------
    def set_controller(self, kind: str):
        """Switch force controller at run time, bumplessly."""
        self.controller = make_controller(kind, self.p)
        self.controller.reset(self.voltage)

    # -- checks ---------------------------------------------------------------
    def check_reading(self, r: Reading) -> str | None:
        """Why a sensor reading is unusable (NaN or out of range), or None."""
        p_max, x, p = 1.2 * self.max_pressure, np.asarray(r.position), np.hstack((r.pa, r.pb))
        if (np.all((self.lo - STROKE_TOLERANCE <= x) & (x <= self.hi + STROKE_TOLERANCE))
                and np.all(np.abs(r.velocity) <= MAX_SPEED) and MIN_PRESSURE <= r.supply <= p_max
                and np.all((MIN_PRESSURE <= p) & (p <= p_max))):
            return None     # every value finite and in range (a NaN fails each comparison)
        for name, values in (('position', r.position), ('velocity', r.velocity), ('pressure_a', r.pa),
                             ('pressure_b', r.pb), ('supply_pressure', r.supply)):
            if (why := _bad(name, values)) is not None:
                return why
        out = (r.position < self.lo - STROKE_TOLERANCE) | (r.position > self.hi + STROKE_TOLERANCE)
        if out.any():
            k = int(np.argmax(out))
            return f'position[{k}] = {r.position[k]:.3f} outside the stroke [{self.lo[k]:.3f}, {self.hi[k]:.3f}]'
        for name, values in (('pressure_a', r.pa), ('pressure_b', r.pb), ('supply_pressure', [r.supply])):
            values = np.asarray(values)
            if np.any((values < MIN_PRESSURE) | (values > 1.2 * self.max_pressure)):
                return f'{name} = {values.tolist()} Pa outside [{MIN_PRESSURE:g}, {1.2 * self.max_pressure:.3g}]'
        if np.any(np.abs(r.velocity) > MAX_SPEED):
            return f'velocity = {r.velocity.tolist()} beyond {MAX_SPEED} m/s'
        return None

    def check_command(self, c: Command) -> str | None:
        """Why a command is unusable, or None."""
        if c.leg_id != self.leg_id:
            return f'leg_id: command for leg {c.leg_id} sent to leg {self.leg_id}'
        if c.mode not in (MODE_IDLE, MODE_SUPPORT, *POSITION_MODES):
            return f'mode: {c.mode} is not a LegCommand.MODE_*'
        for name, values in (('force', c.force), ('position', c.position), ('velocity', c.velocity)):
            if (why := _bad(name, values)) is not None:
                return why
        if np.linalg.norm(c.force) > MAX_FOOT_FORCE:
            return f'force: |{c.force.tolist()}| N beyond {MAX_FOOT_FORCE:g} N'
        if np.linalg.norm(c.velocity) > MAX_SPEED:
            return f'velocity: |{c.velocity.tolist()}| m/s beyond {MAX_SPEED:g} m/s'
        return None

    # -- servo ----------------------------------------------------------------
    def _hold(self, joints, est) -> np.ndarray:
        """Hold the joints where they were when the hold began: P on the position error and the
        transient pressure feedback (``hold_pressure_feedback``, :meth:`_force_change`) that damps
        a loaded cylinder on its oil; from the present voltages' null, so within one servo cycle."""
        if self.hold is None:
            self.hold = joints.copy()
        return self.kx * (self.hold - joints) - self.kp_hold * self._force_change(est)

    def position_loop(self, joints, goal, gain, damping, velocity, feedforward=0.0) -> np.ndarray:
        """Rate-limited reference (bumpless from the current position), a P loop, rate damping
        and a feedforward of the reference speed.

        A valve-controlled actuator integrates its command, so P alone leaves
        the body swinging on the oil of its decomposed legs (6.2) and a swinging
        leg overshooting on the rotary axis; the damping on the measured piston
        speed takes that out. The feedforward is the voltage that moves the
        unloaded actuator at the reference speed (the valve's flow gain), so
        the P loop only corrects and can stay soft: a leg swinging its inertia
        on the oil spring of the rotary actuator (~1 Hz) rings at stiffer gains.

        A reference that lags its goal (a swing turning its leg faster than
        ``position_speed``) closes on it at most at ``position_braking``
        (v <= sqrt(2 a lag) relative to the goal): the plain rate limit stops
        it, and the feedforward with it, from full speed in one servo cycle,
        and the leg's inertia rings on the oil as the foot comes down.
        """
        if self.target is None:
            self.target, self._goal = joints.copy(), None
        previous = goal if self._goal is None else self._goal
        lag = previous - self.target
        closing = np.sign(lag) * np.minimum(np.abs(lag), np.sqrt(2.0 * self.braking * np.abs(lag)) * self.dt)
        step = np.clip(goal - previous + closing, -self.speed * self.dt, self.speed * self.dt)
        self._goal, self.target = goal.copy(), self.target + step
        rate = step / self.dt
        return gain * (self.target - joints) + damping * (rate - np.asarray(velocity, float)) + feedforward * rate

    def speed_feedforward(self, joints, command: Command) -> np.ndarray:
        """The voltages that move the force-controlled actuators at the speed the commanded foot
        velocity asks (the joint speeds J⁻¹ v, Eq. 15). Eq. 70 integrates a standing leg's voltage
        into force; on a moving leg part of the valve's flow makes the motion (force rate
        K_fm (u − v/g), g the loaded valve's speed per volt), so without this term the PI needs a
        force error to keep pace with the body. ``support_feedforward`` is 1/g per actuator.
        Zero where the command asks no motion."""
        if not command.velocity.any():
            return np.zeros(3)
        return self.kff_support * np.linalg.solve(K.jacobian(joints, self.geo), command.velocity)

    def _force_change(self, est) -> np.ndarray:
        """Actuator force minus its low-pass (``swing_pressure_time``): the transient of the pressure
        feedback that damps a swinging leg on its oil spring (the rotary axis rings at ~1 Hz
        with its 40 ms servo); the steady load (weight, friction) passes without a position error.
        """
        if self._slow_force is None:
            self._slow_force = np.asarray(est, float).copy()
        self._slow_force += min(1.0, self.dt / self.tp_swing) * (est - self._slow_force)
        return est - self._slow_force

    def _friction_guard(self, joints, foot_force, normal) -> np.ndarray:
        """Decomposed mode (6.2): the actuator-force error of the horizontal actuators against the
        foot force they should hold: the present thrust, inside ``friction_guard_ratio`` times
        the commanded normal force, with that normal force. A swinging leg touching down
        (``MODE_SWING``) uses it with its measured normal force.

        The body cannot scale thrusts it does not command (its feasibility
        check, 4.3, leaves friction out in this mode), and a position loop
        keeps the actuator force it has built: as the vertical force of a leg
        being unloaded goes, the radial force that balanced it stays and
        pushes the foot sideways, and a leg being loaded carries the thrust
        its place built before its normal force has come: the foot slips.
        The error (J^T, Eq. 12-16) is fed back on the radial and rotary
        actuators, which then shed what the changing normal force no longer holds.
        A swinging foot lands moving (its rotary axis rings on the oil) and the
        body takes its leg into the support only after a sensor period, a body
        cycle and a servo cycle (~110 ms); meanwhile its position loop would
        brace the foot against the soil: the leg sheds that thrust itself
        (with the null start of :meth:`_enter`, graph walk_soft decomposed, max
        F_t/F_n over 60 s runs: median 0.45, five runs -> 0.39, thirteen).
        """
        want = np.array([foot_force[0], foot_force[1], max(float(normal), 0.0)])
        tangential, allowed = math.hypot(want[0], want[1]), self.guard_ratio * want[2]
        if tangential > allowed:
            want[:2] *= allowed / tangential
        return K.actuator_forces(joints, want - foot_force, self.geo)

    def _enter(self, mode: int, joints):
        """Switch modes bumplessly: the force controller continues from the present voltages, but
        a leg coming down from position control starts its horizontal valves at null.

        Those voltages are the swing servo's transient (moving the leg, damping
        its rotary axis on the oil); kept on a foot that has stopped in the
        soil, they keep turning the leg against it and build the thrust the
        foot then slips under (the P gain meets a carried-over integral only at
        ~140 N). With the touch-down guard, graph walk_soft full force control,
        max F_t/F_n over 60 s runs: median 0.44 (five runs) -> 0.36 (thirteen).
        """
        if mode == self.mode:
            return
        keep = np.array([0.0, 1.0, 0.0]) if self.mode in POSITION_CONTROL else np.ones(3)
        self.controller.reset(self.voltage * keep)
        self.feedforward.reset()
        self.target, self.nominal = None, joints.copy()
        self._slow_force = None
        if mode != MODE_IDLE:
            self.hold = None
        self.mode = mode

    def step(self, now: float, reading: Reading | None, command: Command | None,
             earlier: Reading | None = None) -> tuple[np.ndarray, Status]:
        """One servo cycle at time ``now`` [s]: the valve voltages [V] and the status to report.

        ``earlier`` is the sensor reading about 10 ms before ``reading``: the
        force estimate averages the two (Eq. 72).
        """
        status = Status(mode=self.mode)
        stale = 2.0 * self.dt + 1e-9
        why = None if reading is None else self.check_reading(reading)
        if reading is None or now - reading.stamp > stale or why is not None:
            status.fault = FAULT_STALE_SENSORS if why is None else FAULT_BAD_INPUT
            status.reason = why or ('no sensor data' if reading is None else
                                    f'sensor data {now - reading.stamp:.3f} s old (limit {stale:.3f} s)')
            self.voltage = np.zeros(3)   # nothing to close a loop on: valves to null
            self.hold = None
            return self.voltage.copy(), status
        joints = np.asarray(reading.position, float)
        prev = earlier if earlier is not None and self.check_reading(earlier) is None else reading
        est = estimate_force(reading.pa, reading.pb, prev.pa, prev.pb, self.area_a, self.area_b)
        self._report(status, joints, est)

        why = None if command is None else self.check_command(command)
        if command is None or now - command.stamp > stale or why is not None:
            status.fault = FAULT_STALE_COMMAND if why is None else FAULT_BAD_INPUT
            status.reason = why or ('no command' if command is None else
                                    f'command {now - command.stamp:.3f} s old (limit {stale:.3f} s)')
            self._enter(MODE_IDLE, joints)
            return self._out(self._hold(joints, est), status)

        goal = None
        if command.mode in POSITION_MODES:
            try:
                goal = K.inverse(command.position - self.hip, self.geo)
            except K.Unreachable as exc:
                status.fault, status.reason = FAULT_UNREACHABLE, str(exc)
                self._enter(MODE_IDLE, joints)
                return self._out(self._hold(joints, est), status)
            goal[2] = self.centre + math.remainder(goal[2] - self.centre, 2 * math.pi)
            goal = np.clip(goal, self.lo, self.hi)
        self._enter(command.mode, joints)
        if self.mode == MODE_IDLE:
            return self._out(self._hold(joints, est), status)
        if self.mode in POSITION_CONTROL:
            u = self.position_loop(joints, goal, self.kx_swing, self.kv_swing, reading.velocity, self.kff)
            u = u - self.kp_swing * self._force_change(est)
            if self.mode == MODE_SWING and est[1] > self.touching_force:
                u = u + self.guard_gain * self._friction_guard(joints, status.foot_force, status.foot_force[2])
            return self._out(u, status)
        ref = K.actuator_forces(joints, command.force, self.geo)
        if self.use_feedforward:
            ref = self.feedforward.update(now, ref, reading.velocity)
        u = self.controller.update(ref, est, joints, self.nominal, self.dt) + self.speed_feedforward(joints, command)
        status.saturated |= self.controller.saturated
        if self.mode == MODE_DECOMPOSED:   # 6.2: vertical force, horizontal (radial, rotary) position
            pos = self.position_loop(joints, goal, self.kx, self.kv, reading.velocity, self.kff)
            u = np.array([pos[0], u[1], pos[2]]) + self.guard_gain * self._friction_guard(
                joints, status.foot_force, command.force[2])
        return self._out(u, status)

    def _report(self, status: Status, joints, est):
        status.joints = joints.copy()
        status.actuator_force = est
        # The potentiometers measure the pistons; the leg structure between piston and foot
        # gives under the load (k_leg, Fig. 38): the foot is where the loaded joints put it.
        status.foot_position = self.hip + K.forward(joints - est / self.k_leg, self.geo)
        status.foot_force = K.foot_force(joints, est, self.geo)
        if est[1] > self.contact_force:
            self.contact = True
        elif est[1] < self.touching_force:
            self.contact = False
        status.contact = self.contact
        status.end_of_stroke_near = bool(np.any(np.minimum(joints - self.lo, self.hi - joints) < self.margin))

    def _out(self, u, status: Status):
        status.mode = self.mode
        self.voltage = np.clip(u, -self.limit, self.limit)
        status.saturated = status.saturated | (np.abs(u) >= self.limit)
        return self.voltage.copy(), status

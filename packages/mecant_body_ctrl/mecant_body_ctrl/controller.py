"""The body controller's cycle, without ROS (thesis Ch. 4, 6.1).

:class:`BodyController` turns the leg states, the attitude and the operator's
inputs into leg force references: wrench reference (``reference``), support
set, distribution (``distribution``) and feasibility handling
(``feasibility``). The node only translates messages; time is passed in.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from mecant_leg_ctrl import kinematics as K

from . import distribution as D
from . import feasibility as FZ
from . import reference as R
from .errors import InfeasibleDistribution

__all__ = ['LegInput', 'Operator', 'BodyOutput', 'BodyController', 'MODES', 'METHODS']

MODES = ('stand', 'motion', 'utility', 'walk')
SENSOR_FAULTS = (1, 3)   # LegState.FAULT_STALE_SENSORS, FAULT_BAD_INPUT
METHODS = ('pseudoinverse', 'two_phase', 'qp')


@dataclass
class LegInput:
    """What the body controller knows of one leg (from its LegState)."""

    foot: np.ndarray            # body frame [m]
    joints: np.ndarray          # s_r, s_v, alpha
    stamp: float                # [s] sim time of the state
    contact: bool = True
    fault: int = 0


@dataclass
class Operator:
    """Operator inputs already mapped from the joystick."""

    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))   # [m/s] body frame
    rate: np.ndarray = field(default_factory=lambda: np.zeros(3))       # [rad/s]
    utility: tuple[float, float] = (0.0, 0.0)                          # u_x, u_y in [-1, 1]
    deadman: bool = False


@dataclass
class BodyOutput:
    forces: dict[int, np.ndarray]
    wrench: np.ndarray
    achieved: np.ndarray
    feasibility: FZ.Feasibility
    operator_scale: float
    support: list[int]
    altitude: float
    roll: float
    pitch: float
    rule_state: tuple[int, int, int]
    compute_time: float
    held: bool = False                         # distribution failed: last safe forces held
    messages: list[str] = field(default_factory=list)
    positions: dict[int, np.ndarray] = field(default_factory=dict)   # decomposed mode: foot targets, body frame
    search: list[int] = field(default_factory=list)   # healthy legs without contact: force-controlled down (5.3.5)


class BodyController:
    """One body-controller cycle every ``body_control.period``; rules every ``rule_period``."""

    def __init__(self, p: dict):
        self.p = p
        self.geo = K.LegGeometry.from_params(p)
        self.mass, self.g = p['machine.mass'], p['machine.gravity']
        self.hips = np.asarray(p['machine.hip_positions']).reshape(6, 3)
        self.cg = np.asarray(p['machine.cg_offset'])
        self.operator_ref = R.OperatorReference(self.mass, p['machine.inertia'], p['body_control.accel_filter'])
        self.utility = R.UtilityForce(p['body_control.utility_fc'], p['body_control.utility_fmax'],
                                      p['body_control.utility_point'], p['body_control.utility_ramp'])
        self.mode = 'stand'
        self.method = p['distribution.method']
        self.plane = p['distribution.plane']
        self.altitude_ref = p['machine.nominal_altitude']
        self._qp = D.QPDistributor(mu=p['distribution.mu'], min_normal=p['distribution.min_normal_force'])
        ps, ah, av = p['hydraulics.supply_pressure'], p['hydraulics.area_a'], p['hydraulics.area_b']
        rot = p['hydraulics.rot_displacement'] * ps
        self.actuator_limits = np.array([[-av[0] * ps, ah[0] * ps], [-av[1] * ps, ah[1] * ps], [-rot, rot]])
        self._filters = [R.HybridMedianFilter(), R.HybridMedianFilter()]
        self._rules: dict[int, list[R.RuleController]] = {}
        self._n_rules = None
        self._rule_out = np.zeros(3)
        self._next_rule = None
        self._last_alt = None
        self._last_t = None
        self._last_forces: dict[int, np.ndarray] = {}
        self._anchors: dict[int, np.ndarray] = {}
        self._attitude: np.ndarray | None = None
        self._alt_prev: float | None = None
        self._alt_rate = 0.0
        self.leg_mode = p['body_control.leg_mode']
        self._velocity = np.zeros(3)
        self._rate = np.zeros(3)

    # --- configuration ------------------------------------------------------
    def set_mode(self, mode: str) -> None:
        if mode not in MODES:
            raise ValueError(f'unknown mode {mode!r}; expected one of {", ".join(MODES)}')
        self.mode = mode

    def set_method(self, method: str, plane: str | None = None) -> None:
        if method not in METHODS:
            raise ValueError(f'unknown distribution method {method!r}; expected one of {", ".join(METHODS)}')
        if plane is not None and plane not in D.PLANES:
            raise ValueError(f'unknown plane {plane!r}; expected one of {", ".join(D.PLANES)}')
        self.method = method
        self.plane = plane or self.plane

    def set_altitude(self, altitude: float) -> None:
        lo, hi = self.p['body_control.altitude_range']
        if not np.isfinite(altitude) or not lo <= altitude <= hi:
            raise ValueError(f'altitude reference {altitude} outside [{lo}, {hi}] m')
        self.altitude_ref = float(altitude)

    # --- pieces ------------------------------------------------------------------
    def support_set(self, t: float, legs: dict[int, LegInput]) -> list[int]:
        """Legs with a fresh state (<= two servo intervals old), usable sensors and ground contact.

        A leg waiting for commands (FAULT_STALE_COMMAND) or refusing a position
        target (FAULT_UNREACHABLE) is healthy and may support; a leg without
        trustworthy sensors (FAULT_STALE_SENSORS, FAULT_BAD_INPUT) may not.
        """
        timeout = self.p['body_control.stale_leg_timeout']
        return sorted(i for i, leg in legs.items()
                      if t - leg.stamp <= timeout and leg.fault not in SENSOR_FAULTS and leg.contact)

    def _rule_set(self, n: int) -> list[R.RuleController]:
        key = 6 if n >= 6 else 5 if n == 5 else 4
        if key not in self._rules:
            alt = R.RuleParams.from_list(self.p[f'body_control.rules_altitude_{key}'])
            att = R.RuleParams.from_list(self.p[f'body_control.rules_attitude_{key}'])
            self._rules[key] = [R.RuleController(alt, vertical=True), R.RuleController(att), R.RuleController(att)]
        if self._n_rules != key and self._n_rules in self._rules:   # support size changed: start afresh
            for rule in self._rules[key]:
                rule.reset()
        self._n_rules = key
        return self._rules[key]

    def altitude(self, feet: np.ndarray, roll: float, pitch: float) -> float:
        """Height of the body origin over the supporting feet, in the path frame (4.1.3)."""
        path = feet @ R.path_to_body(roll, pitch)      # body -> path: multiply by R^T on the left
        return float(-path[:, 2].mean())

    def _distribute(self, feet, wrench, joints):
        if self.method == 'pseudoinverse':
            return D.pseudoinverse(feet, wrench)
        if self.method == 'two_phase':
            return D.two_phase(feet, wrench, plane=self.plane)
        jac = np.array([K.jacobian(j, self.geo) for j in joints])
        lim = np.tile(self.actuator_limits, (len(feet), 1, 1))
        return self._qp.solve(feet, wrench, jacobians=jac, actuator_limits=lim)

    def _check(self, feet, forces, joints, cg_xy):
        tau = np.array([K.actuator_forces(j, f, self.geo) for j, f in zip(joints, forces)])
        return FZ.assess(feet, forces, mu=self.p['distribution.mu'],
                         min_normal=self.p['distribution.min_normal_force'], cg_xy=cg_xy,
                         min_margin=self.p['distribution.stability_min_margin'],
                         actuator_forces=tau, actuator_limits=np.tile(self._checked_limits(), (len(feet), 1, 1)))

    def _checked_limits(self) -> np.ndarray:
        """Actuator limits that bind: in decomposed mode (6.2) the radial and rotary actuators are
        position-controlled, so only the vertical actuator's force limit applies."""
        if self.leg_mode != 'decomposed':
            return self.actuator_limits
        lim = self.actuator_limits.copy()
        lim[[0, 2]] = [-np.inf, np.inf]
        return lim

    # --- the cycle -------------------------------------------------------------
    def step(self, t: float, legs: dict[int, LegInput], roll: float, pitch: float, gyro, op: Operator) -> BodyOutput:
        """One body-force cycle at time ``t`` [s]."""
        out = self._step(t, legs, roll, pitch, gyro, op)
        out.search = self.searching(t, legs, out.support)
        return out

    def _step(self, t, legs, roll, pitch, gyro, op) -> BodyOutput:
        t0 = time.perf_counter()
        for name, v in (('roll', roll), ('pitch', pitch)):
            if not np.isfinite(v) or abs(v) > 0.8:
                raise ValueError(f'{name} {v} rad is not a plausible attitude')
        gyro = np.asarray(gyro, float)
        if gyro.shape != (3,) or not np.all(np.isfinite(gyro)):
            raise ValueError('gyro rates must be three finite numbers')
        dt = self.p['body_control.period'] if self._last_t is None else max(1e-3, t - self._last_t)
        self._last_t = t
        support = self.support_set(t, legs)
        self._update_anchors(legs, support, dt)
        msgs: list[str] = []
        f_roll, f_pitch = self._fuse(self._filters[0](roll), self._filters[1](pitch), gyro, dt)
        roll, pitch = f_roll, f_pitch
        if len(support) < 3:
            return self._hold(t0, support, f_roll, f_pitch, [f'only {len(support)} supporting legs: holding'])
        feet = np.array([legs[i].foot for i in support])
        joints = np.array([legs[i].joints for i in support])
        alt = self.altitude(feet, roll, pitch)
        rules = self._rule_set(len(support))
        if self._next_rule is None or t >= self._next_rule - 1e-9:
            rp = self.p['body_control.rule_period']
            v_alt = 0.0 if self._last_alt is None else (alt - self._last_alt) / rp
            self._last_alt = alt
            self._rule_out = np.array([
                rules[0].step(self.altitude_ref - alt, v_alt, alt),
                rules[1].step(0.0 - f_roll, gyro[0], alt),
                rules[2].step(0.0 - f_pitch, gyro[1], alt)])
            self._next_rule = (t if self._next_rule is None else self._next_rule) + rp
        # Deadman: released -> velocity references ramp to zero within 0.5 s.
        ramp = dt / 0.5
        want_v = op.velocity if (op.deadman and self.mode in ('motion', 'walk')) else np.zeros(3)
        want_w = op.rate if (op.deadman and self.mode in ('motion', 'walk')) else np.zeros(3)
        vmax, wmax = np.asarray(self.p['body_control.max_speed']), np.asarray(self.p['body_control.max_rate'])
        self._velocity += np.clip(want_v - self._velocity, -ramp * vmax, ramp * vmax)
        self._rate += np.clip(want_w - self._rate, -ramp * wmax, ramp * wmax)
        u_g = R.gravity_direction(roll, pitch)
        base = R.gravity_wrench(u_g, self.mass, self.g, self.cg)
        # Altitude force along the path-frame vertical, attitude torques about body x, y (Eq. 23-24).
        # The corrections join the operator's share: when the support cannot carry them all
        # (4.3 feasibility), they are scaled down with it instead of the cycle giving up.
        up = -u_g
        corr = np.zeros(6)
        if self._alt_prev is not None:   # filtered altitude rate for the damping term
            self._alt_rate += 0.3 * ((alt - self._alt_prev) / dt - self._alt_rate)
        self._alt_prev = alt
        corr[:3] = (self._rule_out[0] - self.p['body_control.altitude_damping'] * self._alt_rate) * up
        corr[3:5] = self._rule_out[1:] - self.p['body_control.attitude_damping'] * gyro[:2]
        oper = self.operator_ref.update(self._velocity, self._rate, gyro, dt)
        oper[:3] += R.friction_force(self._velocity, self.p['body_control.k_fric'])
        if self.mode == 'utility':
            oper = self.utility.update(op.utility[0], op.utility[1], op.deadman, roll, pitch, dt)
        oper = oper + corr
        cg_xy = self.cg[:2]
        failed = []

        def distribute(f, w):
            try:
                return self._distribute(f, w, joints)
            except (InfeasibleDistribution, ValueError) as exc:   # ValueError: e.g. collinear feet
                failed.append(str(exc))
                return None

        def check(f, forces):
            if forces is None:
                out = FZ.Feasibility(upward_force=True)
                out.messages.append(failed[-1])
                return out
            return self._check(f, forces, joints, cg_xy)

        forces, wrench, feas, scale, stab = FZ.feasible_distribution(
            distribute, feet, base, oper, check, cg_xy=cg_xy,
            stabilising_gain=self.p['body_control.stabilising_gain'],
            stabilising_max=self.p['body_control.stabilising_max'])
        if scale < 1.0:
            msgs.append(f'operator share scaled to {scale:.2f}: ' + '; '.join(feas.messages))
        # A leg cannot grip the ground: such a solution is never commanded (4.3). An actuator
        # or friction excess is commanded with its flag raised (the leg servos saturate).
        if forces is None or feas.upward_force:
            out = self._hold(t0, support, f_roll, f_pitch, msgs + ['infeasible distribution: holding last safe forces'])
            feas.change_support_set = True
            out.feasibility = feas
            return out
        result = {i: forces[k] for k, i in enumerate(support)}
        self._last_forces = result
        return BodyOutput(result, wrench, D.resultant(feet, forces), feas, scale, support, alt, f_roll, f_pitch,
                          tuple(r.state for r in rules), time.perf_counter() - t0, messages=msgs + feas.messages,
                          positions=self.foot_targets())

    def _fuse(self, roll: float, pitch: float, gyro: np.ndarray, dt: float) -> tuple[float, float]:
        """Attitude from the (median-filtered) inclinometer and the rate gyro.

        The inclinometer is damped and reads body accelerations as tilt
        (4.1.3); integrating the gyro and pulling the result towards the
        inclinometer with time constant ``attitude_fusion_time`` removes both
        the lag and the false tilt of a swaying body. 0 uses the inclinometer
        alone, as the thesis did.
        """
        tau = self.p['body_control.attitude_fusion_time']
        meas = np.array([roll, pitch])
        if tau <= 0.0 or self._attitude is None:
            self._attitude = meas
        else:
            self._attitude = self._attitude + np.asarray(gyro[:2]) * dt
            self._attitude += min(1.0, dt / tau) * (meas - self._attitude)
        return float(self._attitude[0]), float(self._attitude[1])

    def searching(self, t: float, legs: dict[int, LegInput], support: list[int]) -> list[int]:
        """Fresh, healthy legs without ground contact: sent down under a small force (5.3.5, Figs. 60-63)."""
        timeout = self.p['body_control.stale_leg_timeout']
        return sorted(i for i, leg in legs.items() if i not in support and t - leg.stamp <= timeout
                      and leg.fault not in SENSOR_FAULTS and not leg.contact)

    def _update_anchors(self, legs: dict[int, LegInput], support: list[int], dt: float) -> None:
        """Decomposed mode (6.2): each supporting foot keeps the horizontal place where it joined.

        In motion mode the places move against the body's velocity and yaw
        rate references, so the body sways and turns over its feet.
        """
        self._anchors = {i: self._anchors.get(i, legs[i].foot.copy()) for i in support}
        if self.mode in ('motion', 'walk'):
            c, s_ = np.cos(-self._rate[2] * dt), np.sin(-self._rate[2] * dt)
            for a in self._anchors.values():
                a[:2] = np.array([[c, -s_], [s_, c]]) @ a[:2] - self._velocity[:2] * dt

    def foot_targets(self) -> dict[int, np.ndarray]:
        return {i: a.copy() for i, a in self._anchors.items()}

    def _hold(self, t0, support, roll, pitch, msgs) -> BodyOutput:
        held = {i: f for i, f in self._last_forces.items() if i in support}
        feas = FZ.Feasibility(upward_force=True, change_support_set=True, messages=list(msgs))
        return BodyOutput(held, np.zeros(6), np.zeros(6), feas, 0.0, support, float('nan'), roll, pitch,
                          (0, 0, 0), time.perf_counter() - t0, held=True, messages=msgs,
                          positions=self.foot_targets())

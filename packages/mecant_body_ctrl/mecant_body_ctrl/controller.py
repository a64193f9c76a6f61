"""The body controller's cycle, without ROS (thesis Ch. 4, 6.1).

:class:`BodyController` turns the leg states, the attitude and the operator's
inputs into leg commands. Each concern has its own module: the support set
and its ramps (``support``), attitude, altitude and odometry
(``estimation``), the posture loops (``posture``), walking and motion's
reach (``walking``), the schemes' foot places and leg commands
(``schemes``), the wrench terms (``reference``), the distribution
(``distribution``) and its feasibility check (``feasibility``). This module
orchestrates one cycle and keeps the distribution's fallback chain (4.3: the
operator's share scaled, the QP where a closed form would pull a leg, the
last safe forces held), with the cycle's input and output types; together
that is over 350 lines, kept in one place so that one cycle reads top to
bottom. The node only translates messages; time is passed in.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from mecant_config import kinematics as K
from mecant_config.timing import transport_delay
from mecant_leg_ctrl.force_control import DeadTimePredictor
from mecant_leg_ctrl.leg import MODE_IDLE

from . import distribution as D
from . import feasibility as FZ
from . import gait as G
from . import reference as R
from .estimation import Estimator
from .posture import Posture
from .schemes import FootPlaces, leg_commands
from .support import Support, fresh
from .walking import Walking
from .errors import InfeasibleDistribution, RejectedInput

__all__ = ['LegInput', 'Operator', 'BodyOutput', 'Cycle', 'BodyController', 'MODES', 'METHODS']

MODES = ('stand', 'motion', 'utility', 'walk')
METHODS = ('pseudoinverse', 'two_phase', 'qp')


@dataclass
class LegInput:
    """What the body controller knows of one leg (from its LegState)."""

    foot: np.ndarray            # body frame [m]
    joints: np.ndarray          # s_r, s_v, alpha
    stamp: float                # [s] sim time of the state
    contact: bool = True
    fault: int = 0
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))   # estimated ground force on the foot, body frame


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
    swing: dict[int, np.ndarray] = field(default_factory=dict)   # legs held in the air: foot targets, body frame
    reference: np.ndarray = field(default_factory=lambda: np.zeros(6))   # velocity and rate references (ramped), body frame
    # supporting feet: the velocity relative to the body that the altitude target's ramp to an operator's
    # new reference asks of them, body frame (the legs' speed feedforward, LegCommand.velocity)
    foot_velocity: dict[int, np.ndarray] = field(default_factory=dict)


@dataclass
class Cycle:
    """What one cycle sends: a command for every leg (1..6), the output it came from (None when
    the cycle held: ``problem`` says why)."""

    commands: dict[int, tuple[int, np.ndarray, np.ndarray, np.ndarray]]   # mode, force, position, velocity
    out: BodyOutput | None = None
    problem: str | None = None


def velocity_loop_delay(p: dict) -> float:
    """The velocity loop's transport round trip [s]: command, valve, sensor and state hops, each with
    half its jitter (0 with ``body_control.velocity_predictor`` off)."""
    if not p['body_control.velocity_predictor']:
        return 0.0
    return transport_delay(p, ('command', 'valve', 'sensor', 'state'))


def velocity_predictor(p: dict) -> DeadTimePredictor | None:
    """The velocity loop's Smith predictor (the body's mass over :func:`velocity_loop_delay`), or None."""
    window = velocity_loop_delay(p)
    if window <= 0.0:
        return None
    return DeadTimePredictor(np.full(2, 1.0 / p['machine.mass']), window, p['body_control.period'])


class BodyController:
    """One body-controller cycle every ``body_control.period``; rules every ``rule_period``."""

    def __init__(self, p: dict):
        self.p = p
        self.geo = K.LegGeometry.from_params(p)
        self.mass, self.g = p['machine.mass'], p['machine.gravity']
        self.hips = np.asarray(p['machine.hip_positions']).reshape(6, 3)
        self.cg = np.asarray(p['machine.cg_offset'])
        self.operator_ref = R.OperatorReference(self.mass, p['machine.inertia'], p['body_control.accel_filter'])
        self.velocity_feedback = R.VelocityFeedback(p['body_control.velocity_gain'],
                                                    p['body_control.velocity_integral_gain'],
                                                    p['body_control.velocity_integral_limit'],
                                                    velocity_predictor(p))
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
        self.estimator = Estimator(p)
        self.posture = Posture(p)
        self._last_t = None
        self._last_forces: dict[int, np.ndarray] = {}
        self._last_wrench = np.zeros(6)
        self.places = FootPlaces(p)
        self.leg_mode = p['body_control.leg_mode']
        self._velocity = np.zeros(3)
        self._rate = np.zeros(3)
        self.support = Support(p)
        self.walking = Walking(p, np.asarray(p['machine.nominal_feet']), self.hips, self.cg)
        self._held = False

    # --- configuration ------------------------------------------------------
    def set_mode(self, mode: str) -> None:
        if mode not in MODES:
            raise RejectedInput(f'unknown mode {mode!r}; expected one of {", ".join(MODES)}')
        if self.mode == 'walk' and mode != 'walk':      # legs in the air come down and support
            self.walking.reset()
            self.support.lifted = {}
        self.mode = mode

    def set_gait(self, kind: str) -> None:
        if kind not in G.KINDS:
            raise RejectedInput(f'unknown gait {kind!r}; expected one of {", ".join(G.KINDS)}')
        self.walking.set_gait(kind)

    def set_method(self, method: str, plane: str | None = None) -> None:
        if method not in METHODS:
            raise RejectedInput(f'unknown distribution method {method!r}; expected one of {", ".join(METHODS)}')
        if plane is not None and plane not in D.PLANES:
            raise RejectedInput(f'unknown plane {plane!r}; expected one of {", ".join(D.PLANES)}')
        self.method = method
        self.plane = plane or self.plane

    def set_altitude(self, altitude: float) -> None:
        lo, hi = self.p['body_control.altitude_range']
        if not np.isfinite(altitude) or not lo <= altitude <= hi:
            raise RejectedInput(f'altitude reference {altitude} outside [{lo}, {hi}] m')
        self.altitude_ref = float(altitude)

    def lift_legs(self, legs, feet: dict[int, np.ndarray] | None = None) -> str:
        """Hold ``legs`` in the air (position control), the others on the ground; [] puts all down.

        A leg to lift is first unloaded: its force ramps to zero over
        ``support_ramp_time`` while the others take its share (4.4), then it
        rises ``lift_height``. Refused (ValueError) for an unknown leg id or when
        the remaining legs cannot carry the body: fewer than three, or, with
        ``feet`` (leg -> body-frame foot position) given, a centre of gravity
        less than ``distribution.stability_min_margin`` inside their polygon.
        """
        asked = [int(i) for i in legs]
        twice = sorted({i for i in asked if asked.count(i) > 1})
        if twice:
            raise RejectedInput(f'leg {twice[0]} named twice in {asked}')
        legs = sorted(asked)
        bad = [i for i in legs if i not in range(1, 7)]
        if bad:
            raise RejectedInput(f'unknown leg id {bad[0]}; legs are 1..6')
        stay = [i for i in range(1, 7) if i not in legs]
        if len(stay) < 3:
            raise RejectedInput(f'lifting {legs} leaves {len(stay)} legs to support; at least 3 are needed')
        if feet is not None and all(i in feet for i in stay):
            margin = FZ.stability_margin(np.array([feet[i] for i in stay]), self.cg[:2])
            if margin < self.p['distribution.stability_min_margin']:
                raise RejectedInput(f'legs {stay} would support with a stability margin of {margin:.2f} m '
                                 f'(below {self.p["distribution.stability_min_margin"]:.2f} m)')
        self.support.lifted = {i: self.support.lifted.get(i) for i in legs}
        return f'legs {legs} in the air, {stay} supporting' if legs else 'all legs supporting'

    # --- pieces ------------------------------------------------------------------
    def _distribute(self, feet, wrench, joints, thrust=None):
        """The chosen distribution; decomposed (6.2), the vertical forces for the measured thrusts."""
        if self.leg_mode == 'decomposed' and thrust is not None:
            return D.vertical_with_thrust(feet, wrench, thrust)
        if self.method == 'pseudoinverse':
            return D.pseudoinverse(feet, wrench)
        if self.method == 'two_phase':
            return D.two_phase(feet, wrench, plane=self.plane)
        return self._qp_distribute(feet, wrench, joints)

    def _qp_distribute(self, feet, wrench, joints):
        jac = np.array([K.jacobian(j, self.geo) for j in joints])
        lim = np.tile(self.actuator_limits, (len(feet), 1, 1))
        return self._qp.solve(feet, wrench, jacobians=jac, actuator_limits=lim)

    def _check(self, feet, forces, joints, cg_xy):
        """Feasibility (4.3). In decomposed mode (6.2) the horizontal forces are the measured
        thrusts of the position loops, which no operator scaling changes: friction is reported
        (``max_ratio``) but does not count against the distribution."""
        tau = np.array([K.actuator_forces(j, f, self.geo) for j, f in zip(joints, forces)])
        mu = math.inf if self.leg_mode == 'decomposed' else self.p['distribution.mu']
        return FZ.assess(feet, forces, mu=mu,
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
    def cycle(self, t: float, legs: dict[int, LegInput], attitude: tuple | None, op: Operator) -> Cycle:
        """One cycle as the graph runs it: :meth:`step` on fresh inputs, then every leg's command.

        A leg the cycle does not command (not supporting, swinging or searching) is told to
        hold where it is (``MODE_IDLE``). ``attitude``: the IMU sample, (roll, pitch, gyro, specific
        force or None). Without a fresh one (``attitude`` None), without
        any leg state, or with an input :meth:`step` refuses (:class:`RejectedInput`), every leg holds.
        """
        idle = (MODE_IDLE, np.zeros(3), np.zeros(3), np.zeros(3))
        hold = {i: idle for i in range(1, 7)}
        if attitude is None:
            return Cycle(hold, problem='no fresh IMU: legs hold')
        if not legs:
            return Cycle(hold, problem='no leg state yet: legs hold')
        try:
            roll, pitch, gyro, accel = attitude
            out = self.step(t, legs, roll, pitch, gyro, op, accel=accel)
        except RejectedInput as exc:
            return Cycle(hold, problem=f'input refused: {exc}; legs hold')
        commands = leg_commands(out, self.leg_mode, self.p['body_control.ground_search_force'])
        return Cycle({i: commands.get(i, idle) for i in range(1, 7)}, out)

    def step(self, t: float, legs: dict[int, LegInput], roll: float, pitch: float, gyro, op: Operator,
             accel=None) -> BodyOutput:
        """One body-force cycle at time ``t`` [s]; ``accel``: the IMU's specific force [m/s^2], body frame."""
        if self.mode == 'walk':
            self.walking.plan(t, fresh(self.p, t, legs), op, support=self.support, held=self._held,
                              altitude_ref=self.altitude_ref, can_lift=self.can_lift,
                              body_motion=(self._velocity, float(self._rate[2])))
        elif self.mode == 'motion':
            self.walking.reach(fresh(self.p, t, legs), op)
        self.support.unloading = {i: s for i, s in self.support.unloading.items() if i in self.support.lifted}
        self.support.waited = {i: s for i, s in self.support.waited.items() if i in self.support.lifted}
        out = self._step(t, legs, roll, pitch, gyro, op, accel)
        out.search = self.searching(t, legs, out.support)
        out.swing = self.walking.swing_targets(legs, out.support, self.support.lifted)
        self._held = out.held
        return out

    def can_lift(self, legs: dict[int, LegInput], lift: list[int]) -> bool:
        """The free gait's test of a candidate support set (6.1): the legs that stay carry the weight.

        No ramp may be running, at least three legs stay, the centre of gravity
        is ``stability_min_margin`` inside their polygon now and when the leg
        will be back (the body moving at its velocity reference), and the QP
        finds a distribution of ``1 + gait.load_reserve`` times the weight over
        them that asks no leg to pull (actuator force left for the corrections).
        """
        if self.support.ramping():
            return False
        stay = [i for i in sorted(self.support.before or ()) if i in legs and i not in lift and i not in self.support.lifted]
        if len(stay) < 3:
            return False
        feet = np.array([legs[i].foot for i in stay])
        joints = np.array([legs[i].joints for i in stay])
        # The body keeps moving while the leg is away: the centre of gravity must stay inside
        # the support polygon until the leg is back (swing and both ramps), not only now.
        away = self.p['gait.swing_time'] + 2.0 * self.p['body_control.support_ramp_time']
        later = feet[:, :2] - self._velocity[:2] * away
        if min(FZ.stability_margin(feet, self.cg[:2]), FZ.stability_margin(later, self.cg[:2])) \
                < self.p['distribution.stability_min_margin']:
            return False
        base = R.gravity_wrench(R.gravity_direction(0.0, 0.0), self.mass, self.g, self.cg)
        try:      # the QP: can these feet carry the weight, with a reserve, without pulling (4.3.2)?
            self._qp_distribute(feet, (1.0 + self.p['gait.load_reserve']) * base, joints)
        except InfeasibleDistribution:
            return False
        return True

    def _step(self, t, legs, roll, pitch, gyro, op, accel=None) -> BodyOutput:
        t0 = time.perf_counter()
        for name, v in (('roll', roll), ('pitch', pitch)):
            if not np.isfinite(v) or abs(v) > 0.8:
                raise RejectedInput(f'{name} {v} rad is not a plausible attitude')
        gyro = np.asarray(gyro, float)
        if gyro.shape != (3,) or not np.all(np.isfinite(gyro)):
            raise RejectedInput('gyro rates must be three finite numbers')
        if accel is not None and (np.shape(accel) != (3,) or not np.all(np.isfinite(accel))):
            raise RejectedInput('the specific force must be three finite numbers')
        dt = self.p['body_control.period'] if self._last_t is None else max(1e-3, t - self._last_t)
        self._last_t = t
        support = self.support.select(t, legs)
        msgs: list[str] = []
        f_roll, f_pitch = self.estimator.attitude(roll, pitch, gyro, dt)
        self.estimator.odometry({i: legs[i].foot for i in support}, dt, gyro,   # for the velocity feedback
                                accel=accel, attitude=(f_roll, f_pitch))
        self.places.update(legs, support, dt, roll=f_roll, pitch=f_pitch, leg_mode=self.leg_mode,
                           force_held=self.support.force_held(),
                           body_motion=(self._velocity, float(self._rate[2])) if self.mode in ('motion', 'walk') else None)
        roll, pitch = f_roll, f_pitch
        if len(support) < 3:
            return self._hold(t0, support, f_roll, f_pitch, [f'only {len(support)} supporting legs: holding'])
        feet = np.array([legs[i].foot for i in support])
        joints = np.array([legs[i].joints for i in support])
        alt = self.estimator.altitude(feet, self.places.to_body, support, {i: float(legs[i].force[2]) for i in support},
                                      sinkage=self.leg_mode != 'position')
        # Dead-man released: the velocity references ramp from full scale to zero in stop_time.
        ramp = dt / self.p['body_control.stop_time']
        go = self.walking.scale if self.mode in ('walk', 'motion') else 1.0
        if self.mode == 'motion' and self.walking.note:
            msgs.append(self.walking.note)
        want_v = go * op.velocity if (op.deadman and self.mode in ('motion', 'walk')) else np.zeros(3)
        if self.mode == 'walk' and op.deadman:
            want_v = want_v + np.r_[self.walking.shift, 0.0]
        want_w = go * op.rate if (op.deadman and self.mode in ('motion', 'walk')) else np.zeros(3)
        vmax, wmax = np.asarray(self.p['body_control.max_speed']), np.asarray(self.p['body_control.max_rate'])
        self._velocity += np.clip(want_v - self._velocity, -ramp * vmax, ramp * vmax)
        self._rate += np.clip(want_w - self._rate, -ramp * wmax, ramp * wmax)
        u_g = R.gravity_direction(roll, pitch)
        base = R.gravity_wrench(u_g, self.mass, self.g, self.cg)
        # Altitude force along the path-frame vertical, attitude torques about body x, y (Eq. 23-24).
        # When the support cannot carry everything (4.3 feasibility) the operator's share is
        # scaled down first, then these corrections, instead of the cycle giving up.
        up = -u_g
        corr = self.posture.correction(t, dt, support, altitude=alt, altitude_ref=self.altitude_ref, roll=f_roll,
                                       pitch=f_pitch, gyro=gyro, up=up)
        oper = self.operator_ref.update(self._velocity, self._rate, gyro, dt)
        oper[:3] += R.friction_force(self._velocity, self.p['body_control.k_fric'])
        if self.mode in ('motion', 'walk'):   # velocity feedback: force-controlled legs do not set the speed
            # (its integral in walk mode only: motion mode's moves end at the feet's reach, too short for
            # a steady speed, and the integral only carried the body further past it)
            oper[:2] += self.velocity_feedback.update(self._velocity, self.estimator.velocity, dt,
                                                      integrate=self.mode == 'walk')
            oper[5] += self.p['body_control.yaw_rate_gain'] * (self._rate[2] - gyro[2])
        else:
            self.velocity_feedback.reset()
        if self.mode == 'utility':
            oper = self.utility.update(op.utility[0], op.utility[1], op.deadman, roll, pitch, dt)
        cg_xy = self.cg[:2]
        failed = []

        thrust = self.places.thrusts(support)

        def distribute(f, w, j=joints, h=thrust):
            try:
                return self._distribute(f, w, j, h)
            except InfeasibleDistribution as exc:    # DegenerateSupport too: e.g. collinear feet
                failed.append(str(exc))
                return None

        def check(f, forces, j=joints):
            if forces is None:
                out = FZ.Feasibility(upward_force=True)
                out.messages.append(failed[-1])
                return out
            return self._check(f, forces, j, cg_xy)

        qp_used = []

        def carried(f, w, j=joints, h=thrust):
            """The chosen distribution; where a closed form asks a leg to pull, the QP, which
            finds a distribution without pulling legs whenever one exists (4.3.2)."""
            out = distribute(f, w, j, h)
            if (out is None or check(f, out, j).upward_force) and self.method != 'qp' \
                    and self.leg_mode != 'decomposed':
                try:
                    out = self._qp_distribute(f, w, j)
                    qp_used.append(True)
                except InfeasibleDistribution as exc:
                    failed.append(str(exc))
            return out

        # 4.3: the largest share of the operator's motion the support carries with the
        # corrections; when it cannot carry even the corrections alone, the largest share of those.
        kw = dict(cg_xy=cg_xy, stabilising_gain=self.p['body_control.stabilising_gain'],
                  stabilising_max=self.p['body_control.stabilising_max'])
        forces, wrench, feas, scale, stab = FZ.feasible_distribution(carried, feet, base + corr, oper, check, **kw)
        if not feas.feasible and scale == 0.0 and np.any(corr):
            forces, wrench, feas, share, stab = FZ.feasible_distribution(carried, feet, base, corr, check, **kw)
            msgs.append(f'altitude and attitude corrections scaled to {share:.2f}')
        if qp_used:
            msgs.append('closed-form distribution infeasible: QP used')
        if scale < 1.0:
            msgs.append(f'operator share scaled to {scale:.2f}: ' + '; '.join(feas.messages))
        # A leg cannot grip the ground: such a solution is never commanded (4.3). An actuator
        # or friction excess is commanded with its flag raised (the leg servos saturate).
        if forces is None or feas.upward_force:
            out = self._hold(t0, support, f_roll, f_pitch, msgs + ['infeasible distribution: holding last safe forces'])
            feas.change_support_set = True
            out.feasibility = feas
            return out
        forces = self._ramp(t, dt, support, feet, joints, thrust, forces, base, wrench, carried, check, msgs)
        result = {i: forces[k] for k, i in enumerate(support)}
        self._last_forces, self._last_wrench = result, wrench
        foot_v = -self.posture.target_rate * up   # the feet stay on the ground as the body moves along up
        return BodyOutput(result, wrench, D.resultant(feet, forces), feas, scale, support, alt, f_roll, f_pitch,
                          self.posture.states, time.perf_counter() - t0, messages=msgs + feas.messages,
                          positions=self._places(), reference=np.r_[self._velocity, self._rate],
                          foot_velocity={i: foot_v for i in support})

    def _ramp(self, t, dt, support, feet, joints, thrust, forces, base, wrench, distribute, check,
              msgs) -> np.ndarray:
        """Legs being unloaded or loaded (4.4): ``w F_all + (1 - w) F_rest``, w linear in time, for
        the vertical components; the horizontal ones blend with ``w ** support_thrust_exponent``.

        ``F_rest`` is the distribution without the ramping legs; both give
        the same wrench, so their blend does too (with feet at one height:
        else the horizontal forces' roll and pitch moments differ by their
        height differences times ``w - w**k`` of the horizontal change). With
        k = 2 a leg leaving the support sheds its thrust before its weight
        and a landing leg takes its weight before its thrust: its
        tangential/normal ratio goes as ``w``, so the ratio of the foot
        behind a delayed force loop stays away from the slip limit where
        the normal force is smallest. When the legs that stay cannot carry
        the wrench alone, a step waits up to ``gait.step_patience``
        (:meth:`_waiting_rest`), then the leg stays (:meth:`_stay`).
        """
        moving = [k for k, i in enumerate(support) if i in self.support.lifted or i in self.support.loading]
        if not moving:
            return forces
        self.support.start_loading(t, support, forces)
        stay = [k for k in range(len(support)) if k not in moving]
        rest = distribute(feet[stay], wrench, joints[stay], thrust[stay]) if len(stay) >= 3 else None
        if rest is None or check(feet[stay], rest, joints[stay]).upward_force:
            lifting = [support[k] for k in moving if support[k] in self.support.lifted]
            rest = self._waiting_rest(dt, lifting, feet[stay], base, wrench, joints[stay], thrust[stay],
                                      distribute, check, msgs)
            if rest is None:
                for i in lifting:
                    self._stay(t, i)
                return forces
        w = float(np.mean([self.support.weight(t, support[k]) for k in moving]))
        wh = w ** self.p['body_control.support_thrust_exponent']
        weight = np.array([wh, wh, w])                   # per component: x, y (thrust), z
        blended = weight * forces
        blended[stay] += (1.0 - weight) * rest
        return blended

    def _waiting_rest(self, dt, lifting, feet, base, wrench, joints, thrust, distribute, check, msgs):
        """The legs that stay cannot yet carry ``wrench`` without the lifting legs (4.3): their
        steps wait, each at its present share, while the others carry the largest share of the
        corrections and motion above ``base`` they can without pulling. Returns that distribution,
        or None (the steps are called off) once a step has waited ``gait.step_patience`` or when
        the others, fewer than three or not, cannot carry even ``base``."""
        waited = {i: self.support.waited.get(i, 0.0) + dt for i in lifting}
        if not lifting or len(feet) < 3 or max(waited.values()) > self.p['gait.step_patience']:
            return None

        def upward(f, forces):         # only a pulling leg stops the wait
            return FZ.Feasibility(upward_force=check(f, forces, joints).upward_force)
        rest, _, feas, share, _ = FZ.feasible_distribution(lambda f, w: distribute(f, w, joints, thrust), feet,
                                                           base, wrench - base, upward)
        if feas.upward_force:
            return None
        for i in lifting:              # the unloading ramp's clock stops: the leg keeps its share
            self.support.unloading[i] += dt
        self.support.waited.update(waited)
        msgs.append(f'leg {", ".join(map(str, lifting))} waits to lift: the others carry {share:.2f} '
                    f'of the corrections and motion')
        return rest

    def _stay(self, t: float, leg: int) -> None:
        """The others cannot carry the wrench without ``leg`` (4.3): a step of the gait is called
        off and the leg loaded back from its present share; a lift asked for by the service
        starts its unloading over."""
        self.support.waited.pop(leg, None)
        if self.mode == 'walk' and leg in self.walking.gait.swings:
            weight = self.support.weight(t, leg)
            self.walking.gait.cancel(t, leg)
            del self.support.lifted[leg]
            self.support.unloading.pop(leg, None)
            self.support.loading[leg] = t - weight * self.p['body_control.support_ramp_time']
        else:
            self.support.unloading[leg] = t

    def searching(self, t: float, legs: dict[int, LegInput], support: list[int]) -> list[int]:
        """Fresh, healthy legs without ground contact: sent down under a small force (5.3.5, Figs. 60-63)."""
        return sorted(i for i, leg in fresh(self.p, t, legs).items() if i not in support and i not in self.support.lifted
                      and not leg.contact)

    def _places(self) -> dict[int, np.ndarray]:
        """This cycle's position targets of the supporting feet (decomposed and position schemes)."""
        return self.places.targets(self.leg_mode, self.altitude_ref, self.support.force_held())

    def _hold(self, t0, support, roll, pitch, msgs) -> BodyOutput:
        held = {i: f for i, f in self._last_forces.items() if i in support}
        feas = FZ.Feasibility(upward_force=True, change_support_set=True, messages=list(msgs))
        wrench = self._last_wrench if held else np.zeros(6)     # what the held forces were ordered for
        return BodyOutput(held, wrench.copy(), np.zeros(6), feas, 0.0, support, float('nan'), roll, pitch,
                          (0, 0, 0), time.perf_counter() - t0, held=True, messages=msgs,
                          positions=self._places())

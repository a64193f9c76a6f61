"""Body force/torque reference (thesis 4.1, 4.2, 3.2).

Every wish about the body becomes one six-component wrench in the body
frame (Eq. 22): gravity (Eq. 13-14), the operator's velocity references
(Eq. 15-20), general friction compensation (Eq. 21), the rule-based
altitude and attitude controllers (4.1.3) and, in utility mode, the utility
force (Eq. 9-11, 25-27). Pure numpy; time is passed in.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, fields

import numpy as np

from .errors import RejectedInput

__all__ = ['gravity_wrench', 'OperatorReference', 'friction_force', 'VelocityFeedback', 'path_to_body', 'UtilityForce',
           'HybridMedianFilter', 'RuleParams', 'RuleController', 'IDLE', 'ACCELERATING', 'BRAKING',
           'gravity_direction']


def gravity_direction(roll: float, pitch: float) -> np.ndarray:
    """Unit gravity vector u_g in the body frame from roll (about x) and pitch (about y)."""
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    # R = Rz Ry Rx body->world; u_g = R^T (0, 0, -1)
    return -np.array([-sp, sr * cp, cr * cp])


def gravity_wrench(u_g, mass: float, g: float, p_cg) -> np.ndarray:
    """F_w = -M u_g (Eq. 13, weight M g) and T_w = -M (p_cg x u_g) (Eq. 14), i.e. r x F."""
    u_g = np.asarray(u_g, float)
    f = -mass * g * u_g
    return np.r_[f, np.cross(np.asarray(p_cg, float), f)]


def friction_force(v_ref, k_fric: float) -> np.ndarray:
    """General friction compensation F = k_fric v_d (Eq. 21)."""
    return k_fric * np.asarray(v_ref, float)


class VelocityFeedback:
    """Horizontal body velocity feedback of motion and walk modes: P plus a clamped integral.

    Force-controlled legs do not set the speed: the body moves where the
    wrench's horizontal force meets the losses in the legs' mechanisms and
    the soil (4.1.4). Eq. 21 meets them with k_fric v_d, the P term with a
    force per unit of velocity error, so with P alone the body runs behind
    its reference by loss / gain. The integral of the error (a force growing
    with the distance the body has fallen behind, clamped at ``limit`` [N])
    carries what Eq. 21 does not; it is cleared when the reference is zero,
    since a body at rest has no losses to carry.

    Behind transport, a ``predictor`` (a
    :class:`mecant_leg_ctrl.force_control.DeadTimePredictor` at 1/M per
    axis over the loop's round trip: the body's command to the legs, their
    valves, the sensors and the legs' states back; ours, the thesis's loop had
    no such transport) closes the P term on the measured velocity plus what
    its own forces of that round trip add to the body's mass (F dt / M; the
    plant at low frequency is the body's mass), so the loop crosses over as it
    would without the transport. The integral stays on the measured velocity:
    a steady force meeting the losses moves no mass. A plain Smith predictor on
    an integrating plant rejects load disturbances poorly (Åström, Hang and
    Lim 1994); walking, it costs slip (docs/CLOSED_LOOP.md, Margins), so it is
    off by default (``body_control.velocity_predictor``).
    """

    def __init__(self, gain: float, integral_gain: float, limit: float, predictor=None):
        self.gain, self.integral_gain, self.limit = float(gain), float(integral_gain), float(limit)
        self.predictor = predictor
        self.reset()

    def reset(self) -> None:
        self.integral = np.zeros(2)
        if self.predictor is not None:
            self.predictor.reset()

    def update(self, v_ref, v, dt: float, integrate: bool = True) -> np.ndarray:
        """Force [N] (2,) along the body's x, y from the reference and measured velocities [m/s];
        without ``integrate`` the proportional term alone."""
        v_ref = np.asarray(v_ref, float)[:2]
        error = v_ref - np.asarray(v, float)[:2]
        if integrate and v_ref.any():
            self.integral = np.clip(self.integral + self.integral_gain * error * dt, -self.limit, self.limit)
        else:
            self.integral[:] = 0.0
        if self.predictor is None:
            return self.gain * error + self.integral
        p_force = self.gain * (error - self.predictor.correction())
        self.predictor.record(p_force, dt)
        return p_force + self.integral


class OperatorReference:
    """Velocity and rate references -> force and torque (Eq. 15-20).

    Accelerations are differences of the references over the control interval
    (Eq. 17, 19), low-pass filtered by a first-order exponential filter of
    weight ``alpha`` on the new value. Forces are M a (Eq. 18) plus the
    centripetal force M v_x w_z of a curved path (Eq. 15-16); torques follow
    Euler's equation with the gyroscopic term on the measured rates (Eq. 20).
    """

    def __init__(self, mass: float, inertia, alpha: float = 0.3):
        self.mass = float(mass)
        self.inertia = np.asarray(inertia, float)
        self.alpha = float(alpha)
        self.reset()

    def reset(self) -> None:
        self._v = np.zeros(3)
        self._w = np.zeros(3)
        self._a = np.zeros(3)
        self._dw = np.zeros(3)

    def update(self, v_ref, w_ref, w_meas, dt: float) -> np.ndarray:
        """One control interval; returns the operator wrench (6,)."""
        v_ref, w_ref, w_meas = (np.asarray(x, float) for x in (v_ref, w_ref, w_meas))
        a_raw = (v_ref - self._v) / dt
        dw_raw = (w_ref - self._w) / dt
        self._a += self.alpha * (a_raw - self._a)
        self._dw += self.alpha * (dw_raw - self._dw)
        self._v, self._w = v_ref, w_ref
        force = self.mass * self._a
        force[1] += self.mass * v_ref[0] * w_ref[2]          # F_n = M v_x^2 / r, r = v_x / w_z
        ixx, iyy, izz = self.inertia
        wx, wy, wz = w_meas
        gyro = np.array([wy * wz * (izz - iyy), wx * wz * (ixx - izz), wx * wy * (iyy - ixx)])
        torque = self.inertia * self._dw + gyro
        return np.r_[force, torque]


def path_to_body(roll: float, pitch: float) -> np.ndarray:
    """Rotation from the path frame (XY horizontal, X in the body XZ plane) to the body frame."""
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    return (ry @ rx).T


class UtilityForce:
    """Utility force from one control stick (3.2.1, 4.2) with a dead-man ramp.

    F_u = (F_pmax u_x, F_pmax u_y, F_c) in the path frame (Eq. 9-11), turned
    into the body frame; torque r_u x F_ub (Eq. 25, written as r x F). When the
    dead-man input is released the force ramps linearly to zero within
    ``ramp`` seconds.
    """

    def __init__(self, f_c: float, f_pmax: float, r_u, ramp: float = 0.2):
        self.f_c, self.f_pmax, self.r_u, self.ramp = float(f_c), float(f_pmax), np.asarray(r_u, float), ramp
        self._gain = 0.0
        self._last = np.zeros(3)

    def update(self, u_x: float, u_y: float, deadman: bool, roll: float, pitch: float, dt: float) -> np.ndarray:
        for name, u in (('u_x', u_x), ('u_y', u_y)):
            if not np.isfinite(u) or abs(u) > 1.0 + 1e-9:
                raise RejectedInput(f'utility stick {name}={u} outside [-1, 1]')
        if deadman:
            self._gain = 1.0
            f_path = np.array([self.f_pmax * u_x, self.f_pmax * u_y, self.f_c])
            self._last = path_to_body(roll, pitch) @ f_path
        else:
            self._gain = max(0.0, self._gain - dt / self.ramp) if self.ramp > 0 else 0.0
        f = self._gain * self._last
        return np.r_[f, np.cross(self.r_u, f)]


class HybridMedianFilter:
    """9-sample hybrid median filter for attitude (4.1.3, Heinonen & Neuvo 1987).

    Output: median of the sample four intervals ago, the mean of the four
    before it and the mean of the four after it. Until nine samples exist,
    the plain median of what there is.
    """

    def __init__(self):
        self._buf: deque[float] = deque(maxlen=9)

    def __call__(self, x: float) -> float:
        self._buf.append(float(x))
        b = list(self._buf)
        if len(b) < 9:
            return float(np.median(b))
        return float(np.median([b[4], np.mean(b[:4]), np.mean(b[5:])]))


IDLE, ACCELERATING, BRAKING = 0, 1, 2

#: A correction starts when |error| leaves the dead zone and ends when it is
#: back inside RELEASE_FRACTION of it: the dead zone's own hysteresis (4.1.3),
#: so a signal sitting on the edge does not switch the correction every interval.
RELEASE_FRACTION = 0.5


@dataclass
class RuleParams:
    """The 14 parameters of the rule-based controller of 4.1.3 (one axis, one set per N legs)."""

    dead_zone: float            # 1  accepted error [m or rad]
    accel_pos: float            # 2  correcting force/torque for a positive error [N or N m]
    accel_neg: float            # 3  correcting force/torque for a negative error (magnitude)
    high_extra: float           # 4  extra upward force when high and lifting (altitude)
    high_level: float           # 5  altitude (measured) above which the body is "high" [m]
    braking_distance: float     # 6  start braking within this distance of the reference
    brake_speed: float          # 7  brake only when moving towards the reference faster than this
    brake_force: float          # 8  braking force/torque magnitude
    brake_steps: int            # 9  maximum braking duration [rule intervals]
    brake_steps_short: int      # 10 shorter braking when high, or when a downward motion is braked
    large_speed: float          # 11 speed counted as large [m/s or rad/s]
    large_brake_gain: float     # 12 braking multiplier for large speeds (duration maximised)
    saturation_slope: float     # 13 linear part of Fig. 19 [N/m or N m/rad]
    oscillation_window: int     # 14 intervals in which a dead-zone re-entry counts as chatter

    @classmethod
    def from_list(cls, values) -> 'RuleParams':
        names = [f.name for f in fields(cls)]
        if len(values) != len(names):
            raise ValueError(f'rule parameters need {len(names)} values ({", ".join(names)}), got {len(values)}')
        kw = dict(zip(names, values))
        for k in ('brake_steps', 'brake_steps_short', 'oscillation_window'):
            kw[k] = int(kw[k])
        return cls(**kw)


class RuleController:
    """State machine of the pseudo-code in 4.1.3 for one axis (altitude, roll or pitch).

    ``step(error, speed, level)`` is called every rule interval (160 ms) with
    error = reference - measurement, speed = d(measurement)/dt and the
    measured level (altitude) for the "high" tests; it returns the correcting
    force or torque. ``vertical`` enables the altitude-only rules.
    """

    def __init__(self, params: RuleParams, vertical: bool = False):
        self.p = params
        self.vertical = vertical
        self.reset()

    def reset(self) -> None:
        self.state = IDLE
        self.direction = 0
        self._brake_left = 0
        self._brake_mag = 0.0
        self._since_release = 10 ** 6
        self._hold = 0
        self.output = 0.0

    def _saturation(self, err: float) -> float:
        """Fig. 19: zero in the dead-zone, linear beyond it, limited to the accelerating force."""
        p = self.p
        limit = p.accel_pos if err > 0 else p.accel_neg
        mag = min(limit, p.saturation_slope * (abs(err) - p.dead_zone)) if p.saturation_slope > 0 else limit
        return float(np.sign(err)) * max(mag, 0.0)

    def _accelerate(self, err: float, level: float) -> float:
        p = self.p
        if self.vertical:
            out = p.accel_pos if err > 0 else -p.accel_neg
            if err > 0 and level > p.high_level:
                out += p.high_extra
            return out
        return self._saturation(err)

    def _release(self) -> float:
        """Back to error checking; a release soon after the last one is chatter: hold one more interval.

        The extra interval is granted once per release (a second request
        releases), so a sign change of the error can never keep a stale
        output alive.
        """
        if self._since_release <= self.p.oscillation_window and self._hold == 0:
            self._hold = 1
            return self.output
        self.state, self.direction, self._hold = IDLE, 0, 0
        self._since_release = 0
        self.output = 0.0
        return 0.0

    def step(self, error: float, speed: float, level: float = 0.0) -> float:
        p = self.p
        self._since_release += 1
        toward = speed * self.direction        # > 0: measurement moving towards the reference
        if self.state == IDLE:
            if abs(error) > p.dead_zone:
                self.state = ACCELERATING
                self.direction = 1 if error > 0 else -1
                self.output = self._accelerate(error, level)
            else:
                self.output = 0.0
            return self.output
        if self.state == ACCELERATING:
            if self._hold:                                       # the extra interval against chatter
                if abs(error) <= RELEASE_FRACTION * p.dead_zone or error * self.direction <= 0:
                    return self._release()
                self._hold = 0                                   # error grew again: keep correcting
            if error * self.direction <= 0 or abs(error) <= RELEASE_FRACTION * p.dead_zone:   # overshoot or well inside
                return self._release()
            if abs(error) < p.braking_distance:
                if toward < p.brake_speed:                       # slow: keep the (small) Fig. 19 correction
                    self.output = self._accelerate(error, level)
                    return self.output
                self.state = BRAKING
                steps = p.brake_steps
                if self.vertical and ((level > p.high_level and self.direction > 0) or self.direction < 0):
                    steps = p.brake_steps_short                  # high and lifting, or braking a descent
                mag = p.brake_force
                if abs(speed) > p.large_speed:
                    mag *= p.large_brake_gain
                    steps = p.brake_steps
                self._brake_left, self._brake_mag = steps, mag
                self.output = -self.direction * mag
                return self.output
            self.output = self._accelerate(error, level)
            return self.output
        # BRAKING
        self._brake_left -= 1
        if toward <= 0 or self._brake_left <= 0:
            self.state, self.direction, self.output = IDLE, 0, 0.0
            self._since_release = 10 ** 6
            return 0.0
        self.output = -self.direction * self._brake_mag
        return self.output

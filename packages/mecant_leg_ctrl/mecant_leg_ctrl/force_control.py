"""Actuator force estimation, force controllers and friction feedforward (thesis 5.2-5.4).

Everything works on numpy arrays over a leg's actuators (s_r, s_v, alpha)
or any other set: ``axis_scale`` maps each actuator's force domain onto the
vertical actuator's, on which the thesis tuned its tables (5.3.2, 5.4.1:
"linearly scaled versions of the parameters ... with the other actuators").

Controllers share one interface (:class:`ForceController`): ``update(ref,
est, x, x_ref, dt) -> voltage`` and ``reset(voltage)`` for bumpless transfer
(the next output continues from ``voltage``). Voltages are before the DA
converter; the caller clips and quantises. Pure numpy, no ROS.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np

from mecant_config.timing import transport_delay

__all__ = ['estimate_force', 'interpolate_gain', 'performance_index', 'ForceController', 'LoadAdaptivePI',
           'DeadTimePredictor', 'make_predictor',
           'ComplianceController', 'FuzzyController', 'HybridController', 'FrictionFeedforward',
           'make_controller', 'CONTROLLERS']


def estimate_force(pa, pb, pa_prev, pb_prev, area_a, area_b) -> np.ndarray:
    """F_hat = p_a A_a - p_b A_b on the mean of the reading now and 10 ms earlier (Eq. 72, 5.2)."""
    return 0.5 * (np.asarray(pa) + pa_prev) * area_a - 0.5 * (np.asarray(pb) + pb_prev) * area_b


def interpolate_gain(table_force, table_gain, force) -> np.ndarray:
    """I-gain from the piecewise-linear table over |force reference| (Fig. 52)."""
    return np.interp(np.abs(force), table_force, table_gain)


def performance_index(error, k: float = 0.01) -> float:
    """I = sum e^2 + k |delta e| over the servo errors (Eq. 73)."""
    e = np.asarray(error, float)
    return float(np.sum(e ** 2) + k * np.sum(np.abs(np.diff(e))))


class ForceController:
    """Interface: one voltage per actuator from force reference and estimate."""

    def __init__(self, n: int):
        self.n = n

    def reset(self, voltage=0.0, x=None):
        """Continue from ``voltage`` at the next update (bumpless transfer)."""

    def update(self, ref, est, x, x_ref, dt) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def saturated(self) -> np.ndarray:
        """Actuators whose integral (or equivalent state) sits at its clamp."""
        return np.zeros(self.n, bool)


class DeadTimePredictor:
    """Smith predictor of what the commands still in transit make: here the force the valves are
    already making (Eq. 70, F = K_fm/s U); the body's velocity loop uses it too
    (:class:`mecant_body_ctrl.reference.VelocityFeedback`, F/M s).

    A servo instant sees the pressures of ``sensor_delay`` ago, and its voltage
    reaches the valve ``valve_delay`` later: what the voltages of the last
    ``window`` (the two together) add to the force is not in the estimate yet.
    With the P part of the voltage (the integral holds the force where it is)
    and the integrator's rate ``K_fm`` per axis [N/(V s)], :meth:`correction`
    is that force; the controller closes its loop on estimate + correction, as
    if there were no transport between it and the leg. Each command counts for
    the span it was issued for (the ``period`` unless :meth:`record` is told).
    """

    def __init__(self, rate, window: float, period: float):
        self.rate = np.asarray(rate, float)
        self.window, self.period = window, period
        self.history: deque[tuple[np.ndarray, float]] = deque(maxlen=math.ceil(self.window / period - 1e-9) + 1)

    def reset(self) -> None:
        self.history.clear()

    def correction(self) -> np.ndarray:
        """Force the last ``window`` of voltages adds beyond the estimate [N] (per axis)."""
        total, age = np.zeros_like(self.rate), 0.0
        for p_part, span in reversed(self.history):                     # issued ``age`` ago
            total += self.rate * p_part * max(min(self.window - age, span), 0.0)
            age += span
        return total

    def record(self, p_part, span: float | None = None) -> None:
        """The P part of the voltage just sent, counting for ``span`` [s] (default: the period)."""
        self.history.append((np.array(p_part, float), self.period if span is None else float(span)))


class LoadAdaptivePI(ForceController):
    """Constant small P, I-gain scheduled from the force reference, integral clamped (5.3.2),
    closed on the estimate plus the :class:`DeadTimePredictor`'s correction (if given)."""

    def __init__(self, p_gain, table_force, table_gain, integral_limit, reschedule=0.1, scale=1.0,
                 predictor: DeadTimePredictor | None = None):
        scale = np.asarray(scale, float)
        super().__init__(scale.size)
        self.scale, self.p_gain = scale, p_gain / scale
        self.table_force, self.table_gain = np.asarray(table_force), np.asarray(table_gain)
        self.limit, self.reschedule = integral_limit, reschedule
        self.integral = np.zeros(self.n)
        self.scheduled_ref = np.full(self.n, np.nan)
        self.i_gain = np.zeros(self.n)
        self.predictor = predictor

    def reset(self, voltage=0.0, x=None):
        self.integral = np.clip(np.broadcast_to(voltage, (self.n,)).astype(float), -self.limit, self.limit)
        self.scheduled_ref[:] = np.nan
        if self.predictor is not None:
            self.predictor.reset()

    def _schedule(self, ref):
        """Re-interpolate where the reference moved by more than ``reschedule`` (5.3.2)."""
        old = self.scheduled_ref
        moved = ~np.isfinite(old) | (np.abs(ref - old) > self.reschedule * np.maximum(np.abs(old), 1e-9))
        self.scheduled_ref = np.where(moved, ref, old)
        gain = interpolate_gain(self.table_force, self.table_gain, ref / self.scale) / self.scale
        self.i_gain = np.where(moved, gain, self.i_gain)

    def update(self, ref, est, x, x_ref, dt):
        ref = np.asarray(ref, float)
        self._schedule(ref)
        if self.predictor is not None:
            est = est + self.predictor.correction()
        error = ref - est
        self.integral = np.clip(self.integral + self.i_gain * error * dt, -self.limit, self.limit)
        p_part = self.p_gain * error
        if self.predictor is not None:
            self.predictor.record(p_part)
        return p_part + self.integral

    @property
    def saturated(self):
        return np.abs(self.integral) >= self.limit


class ComplianceController(ForceController):
    """Position loop whose reference is shifted by a filtered PI of the force error (5.3.1, Fig. 47)."""

    def __init__(self, p_gain, i_gain, filter_weight, position_gain, scale=1.0):
        scale = np.asarray(scale, float)
        super().__init__(scale.size)
        self.p, self.i = p_gain * scale, i_gain * scale   # [m/N]: a smaller force domain moves further per N
        self.w, self.kx = filter_weight, np.broadcast_to(position_gain, (self.n,))
        self.sum = np.zeros(self.n)
        self.correction = np.zeros(self.n)
        self.offset = np.zeros(self.n)

    def reset(self, voltage=0.0, x=None):
        self.sum[:] = 0.0
        self.correction[:] = 0.0
        self.offset = np.broadcast_to(voltage, (self.n,)).astype(float)

    def update(self, ref, est, x, x_ref, dt):
        error = np.asarray(ref, float) - est
        self.sum += error
        raw = self.p * error + self.i * self.sum
        self.correction = self.w * self.correction + (1.0 - self.w) * raw   # exponential filter (Fig. 49)
        self.offset *= 0.5                                                   # fade out the bumpless offset
        return self.kx * (np.asarray(x_ref) + self.correction - x) + self.offset


class FuzzyController(ForceController):
    """Four-rule fuzzy controller on error and rate, area defuzzification (5.3.3, Eq. 74-75).

    Error is ``estimate - reference`` (Ying et al. 1990). Memberships over
    [-1, 1] after scaling (Fig. 54); rules (e.p & r.p) -> negative,
    (e.p & r.n) and (e.n & r.p) -> zero, (e.n & r.n) -> positive, each with
    the minimum of its memberships as height h. Output areas: Eq. 74 for the
    signed outputs, Eq. 75 for zero; the centre of gravity with weights
    (-1, 0, 0, 1) is the relative output, times the output gain, **added to
    the previous voltage**. One parameter set per force class.
    """

    def __init__(self, classes, error_gain, rate_gain, output_gain, c, w, limit, scale=1.0):
        scale = np.asarray(scale, float)
        super().__init__(scale.size)
        self.scale, self.classes = scale, np.asarray(classes)
        self.ge, self.gr, self.gu = (np.asarray(g, float) for g in (error_gain, rate_gain, output_gain))
        self.c, self.w, self.limit = c, w, limit
        self.voltage = np.zeros(self.n)
        self.last_error = None

    def reset(self, voltage=0.0, x=None):
        self.voltage = np.broadcast_to(voltage, (self.n,)).astype(float).copy()
        self.last_error = None

    def relative_output(self, e, r) -> np.ndarray:
        """Defuzzified output in [-1, 1] for scaled error ``e`` and rate ``r`` (Fig. 57)."""
        ep = np.clip((np.asarray(e) + 1.0) / 2.0, 0.0, 1.0)
        rp = np.clip((np.asarray(r) + 1.0) / 2.0, 0.0, 1.0)
        en, rn = 1.0 - ep, 1.0 - rp
        h = [np.minimum(ep, rp), np.minimum(ep, rn), np.minimum(en, rp), np.minimum(en, rn)]
        signed = [hi * (self.w - self.c * hi / 2.0) for hi in (h[0], h[3])]   # Eq. 74
        zero = [hi * self.c * (2.0 - hi) for hi in (h[1], h[2])]              # Eq. 75
        total = signed[0] + signed[1] + zero[0] + zero[1]
        return np.where(total > 0, (signed[1] - signed[0]) / np.where(total > 0, total, 1.0), 0.0)

    def update(self, ref, est, x, x_ref, dt):
        error = np.asarray(est, float) - ref
        rate = np.zeros(self.n) if self.last_error is None else (error - self.last_error) / dt
        self.last_error = error
        k = np.searchsorted(self.classes, np.abs(ref) / self.scale)   # 0 small, 1 medium, 2 large
        e = self.ge[k] / self.scale * error
        r = self.gr[k] / self.scale * rate
        self.voltage = np.clip(self.voltage + self.gu[k] * self.relative_output(e, r), -self.limit, self.limit)
        return self.voltage.copy()

    @property
    def saturated(self):
        return np.abs(self.voltage) >= self.limit


class HybridController(ForceController):
    """u = K_f (f_ref - f_est) + K_p (x_ref - x) (Eq. 76; signs for U > 0 = more force)."""

    def __init__(self, force_gain, position_gain, scale=1.0):
        scale = np.asarray(scale, float)
        super().__init__(scale.size)
        self.kf, self.kp = force_gain / scale, np.broadcast_to(position_gain, (self.n,))

    def update(self, ref, est, x, x_ref, dt):
        return self.kf * (np.asarray(ref, float) - est) + self.kp * (np.asarray(x_ref) - x)


class FrictionFeedforward:
    """Static (Table 3, 5.4.1) and viscous/Coulomb (Fig. 73, 5.4.2) compensation of the reference.

    Static: when an actuator's reference changes while it is at rest, its new
    |reference| is classified (``force_classes``) and the change as small or
    large (``change_limit``); the table value for a decrease or an increase
    of |F| is added for ``duration`` seconds, its sign flipped for negative
    forces. Viscous: on a filtered speed, ``coulomb + viscous |v|`` is added
    only when the actuator moves in the direction of its reference force.
    Classes and magnitudes scale by ``axis_scale``.
    """

    def __init__(self, classes, change_limit, small, large, duration, coulomb, viscous, speed_threshold,
                 speed_filter, scale=1.0):
        scale = np.asarray(scale, float)
        self.n, self.scale = scale.size, scale
        self.classes, self.change_limit = np.asarray(classes), change_limit
        self.small = np.asarray(small, float).reshape(-1, 2)
        self.large = np.asarray(large, float).reshape(-1, 2)
        self.duration, self.threshold, self.alpha = duration, speed_threshold, speed_filter
        self.coulomb, self.viscous = np.asarray(coulomb, float), np.asarray(viscous, float)
        self.reset()

    def reset(self):
        self.last_ref = None
        self.static = np.zeros(self.n)
        self.until = np.full(self.n, -np.inf)
        self.speed = np.zeros(self.n)

    def static_value(self, old, new) -> np.ndarray:
        """Table 3 compensation for a reference change ``old -> new`` (vertical-actuator units)."""
        k = np.minimum(np.searchsorted(self.classes, np.abs(new)), len(self.classes) - 1)
        table = np.where((np.abs(new - old) < self.change_limit)[:, None], self.small[k], self.large[k])
        value = np.where(np.abs(new) >= np.abs(old), table[:, 1], table[:, 0])
        return np.where(new < 0, -value, value)

    def update(self, t: float, ref, speed) -> np.ndarray:
        """The compensated force reference at time ``t``."""
        ref = np.asarray(ref, float)
        self.speed = self.alpha * np.asarray(speed, float) + (1.0 - self.alpha) * self.speed
        at_rest = np.abs(self.speed) < self.threshold
        if self.last_ref is not None:
            changed = (np.abs(ref - self.last_ref) > 1e-3 * self.scale) & at_rest
            value = self.static_value(self.last_ref / self.scale, ref / self.scale) * self.scale
            self.static = np.where(changed, value, self.static)
            self.until = np.where(changed, t + self.duration, self.until)
        self.last_ref = ref.copy()
        static = np.where(t < self.until, self.static, 0.0)
        along = (np.sign(self.speed) == np.sign(ref)) & ~at_rest
        viscous = np.where(along, np.sign(self.speed) * (self.coulomb + self.viscous * np.abs(self.speed)), 0.0)
        return ref + static + viscous


CONTROLLERS = ('pi', 'compliance', 'fuzzy', 'hybrid')


def make_controller(kind: str, p: dict, axes=(0, 1, 2)) -> ForceController:
    """The controller named by ``leg_control.controller`` for the given actuator axes."""
    c = 'leg_control.'
    scale = np.asarray(p[c + 'axis_scale'], float)[list(axes)]
    kx = np.asarray(p[c + 'position_gain'], float)[list(axes)]
    if kind == 'pi':
        return LoadAdaptivePI(p[c + 'pi_p_gain'], p[c + 'pi_table_force'], p[c + 'pi_table_gain'],
                              p[c + 'pi_integral_limit'], p[c + 'pi_reschedule'], scale, make_predictor(p, axes))
    if kind == 'compliance':
        return ComplianceController(p[c + 'compliance_p'], p[c + 'compliance_i'], p[c + 'compliance_filter'],
                                    kx, scale)
    if kind == 'fuzzy':
        return FuzzyController(p[c + 'fuzzy_force_classes'], p[c + 'fuzzy_error_gain'], p[c + 'fuzzy_rate_gain'],
                               p[c + 'fuzzy_output_gain'], p[c + 'fuzzy_c'], p[c + 'fuzzy_w'],
                               p['hydraulics.voltage_limit'], scale)
    if kind == 'hybrid':
        return HybridController(p[c + 'hybrid_force_gain'], p[c + 'hybrid_position_gain'], scale)
    raise ValueError(f'leg_control.controller: unknown controller {kind!r} (one of {", ".join(CONTROLLERS)})')


def make_predictor(p: dict, axes=(0, 1, 2)) -> DeadTimePredictor | None:
    """The :class:`DeadTimePredictor` for the configured leg-side transport (``transport.sensor_delay``
    and ``valve_delay``, each with half its jitter); None without delay or with
    ``leg_control.predictor_rate`` zero."""
    window = transport_delay(p, ('sensor', 'valve'))
    rate = np.asarray(p['leg_control.predictor_rate'], float)[list(axes)]
    if window <= 0.0 or not np.any(rate):
        return None
    return DeadTimePredictor(rate, window, p['leg_control.servo_period'])


def make_feedforward(p: dict, axes=(0, 1, 2)) -> FrictionFeedforward:
    """Friction feedforward from the ``leg_control.ff_*`` parameters."""
    c = 'leg_control.'
    ix = list(axes)
    return FrictionFeedforward(p[c + 'ff_force_classes'], p[c + 'ff_change_limit'], p[c + 'ff_small_change'],
                               p[c + 'ff_large_change'], p[c + 'ff_duration'],
                               np.asarray(p[c + 'ff_coulomb'])[ix], np.asarray(p[c + 'ff_viscous'])[ix],
                               p[c + 'ff_speed_threshold'], p[c + 'speed_filter'],
                               np.asarray(p[c + 'axis_scale'], float)[ix])

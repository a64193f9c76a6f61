"""The posture loops and the velocity feedback identified on the standing machine: frequency responses, loop gains, margins.

The body controller's posture loops (:class:`mecant_body_ctrl.posture.Posture`)
close on one correction wrench. :func:`identify` runs the offline machine
standing, adds a stepped sine ``d`` to one axis of that correction (the
altitude force along the path-frame vertical, or the roll or pitch torque)
and records, every body cycle, what the loop sees: the controlled variable
``y`` (the altitude over the feet, or the filtered roll or pitch), the
measured rate (the altitude's finite difference as the damping takes it, or
the gyro) and the feedback part ``fb`` of the correction. With ``u = fb + d``
the plant's frequency responses are ``P_y = Y / U`` and ``P_rate = R / U``
and the loop gain as it runs is ``L = -FB / U`` (every term, the thesis's
rules included), each from the Fourier coefficients at the excitation
frequency over whole periods after a settling time.

The ``velocity`` axis is the horizontal velocity feedback of motion and walk
modes (:class:`mecant_body_ctrl.reference.VelocityFeedback`): the machine
stands in motion mode with a zero velocity reference, the excitation is added
to the feedback's force along the body's x axis, and the loop sees the
estimated speed (:mod:`mecant_body_ctrl.estimation`: the odometry with the
accelerometer; the rate) and its integral (``y``, the distance the body has
moved as the estimate measures it). Its loop runs with the P term
alone (motion mode); walk mode's integral is the "stiffness" of
:func:`linear_loop` on the identified plant and the P gain its "damping".

:func:`linear_loop` gives the loop gain of the stiffness and damping terms
alone for any gains on the identified plant (``L = K P_y + D P_rate``), and
:func:`margins` the gain and phase margins of a loop gain on its frequency
grid. So the gains can be chosen on the identified plant and checked in the
loop. Pure numpy (and the offline runner); no rclpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ['AXES', 'Response', 'identify', 'linear_loop', 'margins', 'rate_filter', 'FREQUENCIES']

AXES = ('altitude', 'roll', 'pitch', 'velocity')
FREQUENCIES = (0.3, 0.45, 0.6, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.2, 4.0, 5.0, 6.3, 8.0)   # [Hz]
AMPLITUDE = {'altitude': 600.0, 'roll': 400.0, 'pitch': 800.0, 'velocity': 400.0}      # [N, N m]


@dataclass
class Response:
    """Frequency responses of one loop at ``f`` [Hz] (complex arrays)."""

    axis: str
    f: np.ndarray
    p_y: np.ndarray          # controlled variable / total correction
    p_rate: np.ndarray       # measured rate / total correction
    loop: np.ndarray         # the loop gain as it ran, -FB / U
    samples: dict = field(default_factory=dict)


def _schedule(freqs) -> list[tuple[float, float, float]]:
    """(start, measure-from, end) [s, from the start of the excitation] per frequency: settle two
    periods (at least 1 s), measure four (at least 2 s, whole periods)."""
    out, t = [], 0.0
    for f in freqs:
        period = 1.0 / f
        settle = period * math.ceil(max(2.0, 1.0 / period))
        measure = period * math.ceil(max(4.0, 2.0 / period))
        out.append((t, t + settle, t + settle + measure))
        t += settle + measure
    return out


def _coefficient(t, x, f) -> complex:
    """Fourier coefficient of ``x`` at ``f`` over the samples ``t`` (whole periods, uniform steps)."""
    w = 2.0 * math.pi * f
    return complex(2.0 / len(t) * np.sum((np.asarray(x) - np.mean(x)) * np.exp(-1j * w * np.asarray(t))))


def _hook_velocity(m, excitation, started, rec) -> None:
    """Excite the x force of ``m``'s velocity feedback (motion mode) and record, per body cycle,
    (time since the start, distance travelled by the odometry, its velocity, the P term, excitation)."""
    feedback = m.body.velocity_feedback
    original = feedback.update
    clock = [0.0, 0.0]                                  # time since the start, distance travelled

    def excited(v_ref, v, dt, integrate=True):
        force = original(v_ref, v, dt, integrate)
        if started() is None:
            return force
        te, d = clock[0], excitation(clock[0])
        clock[0] += dt
        clock[1] += float(v[0]) * dt
        rec.append((te, clock[1], float(v[0]), float(force[0]), d))
        return force + np.array([d, 0.0])
    feedback.update = excited
    m.body.set_mode('motion')


def _hook_posture(m, k: int, excitation, started, rec) -> None:
    """Excite posture axis ``k`` (altitude along the path-frame vertical, roll or pitch torque) of
    ``m``'s correction wrench and record (time since the start, y, rate, feedback, excitation)."""
    posture = m.body.posture
    original = posture.correction
    prev = [None]

    def excited(t, dt, support, *, altitude, altitude_ref, roll, pitch, gyro, up):
        corr = original(t, dt, support, altitude=altitude, altitude_ref=altitude_ref, roll=roll, pitch=pitch,
                        gyro=gyro, up=up)
        if started() is None:
            return corr
        y = (altitude, roll, pitch)[k]
        if k == 0:
            rate = 0.0 if prev[0] is None else (altitude - prev[0]) / dt
            prev[0] = altitude
            fb = float(corr[:3] @ up)
        else:
            rate = float(gyro[k - 1])
            fb = float(corr[2 + k])
        te = t - started()
        d = excitation(te)
        if k == 0:
            corr[:3] += d * up
        else:
            corr[2 + k] += d
        rec.append((te, y, rate, fb, d))
        return corr
    posture.correction = excited


def identify(p: dict, axis: str, *, legs_lifted: tuple[int, ...] = (), freqs=FREQUENCIES,
             amplitude: float | None = None, settle: float = 3.0, seed: int = 0, scenario: str = 'flat') -> Response:
    """Stepped-sine identification of one posture loop (or of the velocity feedback, in motion
    mode) of the machine standing on ``scenario`` with ``legs_lifted`` held in the air (offline runner)."""
    from mecant_config.timing import to_s

    from .offline import OfflineMachine
    k = AXES.index(axis)
    amp = AMPLITUDE[axis] if amplitude is None else amplitude
    m = OfflineMachine(p, scenario, seed)
    plan = _schedule(freqs)
    start = [None]
    rec: list[tuple[float, float, float, float, float]] = []      # t, y, rate, fb, d

    def excitation(te: float) -> float:          # [s] since the start -> the excitation
        seg = next((s for s in plan if s[0] <= te < s[2]), None)
        return 0.0 if seg is None else amp * math.sin(2.0 * math.pi * freqs[plan.index(seg)] * (te - seg[0]))

    if axis == 'velocity':
        _hook_velocity(m, excitation, lambda: start[0], rec)
    else:
        _hook_posture(m, k, excitation, lambda: start[0], rec)
    try:
        m.run(1.0)
        if legs_lifted:
            m.body.lift_legs(list(legs_lifted))
        m.run(settle)
        start[0] = to_s(m.sim.t_ns)
        m.run(plan[-1][2] + 0.05)
    finally:
        m.close()
    r = np.array(rec)
    p_y, p_rate, loop = [], [], []
    for f, (_, a, b) in zip(freqs, plan):
        w = (r[:, 0] >= a) & (r[:, 0] < b)
        t = r[w, 0]
        Y, R, FB, D = (_coefficient(t, r[w, c], f) for c in (1, 2, 3, 4))
        U = FB + D
        p_y.append(Y / U)
        p_rate.append(R / U)
        loop.append(-FB / U)
    return Response(axis, np.asarray(freqs, float), np.array(p_y), np.array(p_rate), np.array(loop),
                    samples={'t': r[:, 0], 'y': r[:, 1], 'fb': r[:, 3], 'd': r[:, 4]})


def rate_filter(f, period: float, weight: float) -> np.ndarray:
    """Frequency response of the altitude rate's exponential filter ``r += weight (rate - r)``
    run every ``period`` s (:class:`mecant_body_ctrl.posture.Posture`)."""
    z = np.exp(1j * 2.0 * np.pi * np.asarray(f, float) * period)
    return weight / (1.0 - (1.0 - weight) / z)


def smith_rate(f, gain: float, mass: float, delay: float) -> np.ndarray | float:
    """What the velocity loop's Smith predictor (:class:`mecant_body_ctrl.reference.VelocityFeedback`)
    makes of its P term: the term closes on v + (1 - e^(-s delay)) F / (M s), so ``gain`` acts as
    ``gain / (1 + gain (1 - e^(-s delay)) / (M s))``; returns that factor (1 without delay)."""
    if delay <= 0.0:
        return 1.0
    s = 2j * np.pi * np.asarray(f, float)
    return 1.0 / (1.0 + gain * (1.0 - np.exp(-s * delay)) / (mass * s))


def linear_loop(r: Response, stiffness: float, damping: float, rate: np.ndarray | float = 1.0) -> np.ndarray:
    """The loop gain of the stiffness and damping terms alone on the identified plant:
    ``K P_y + D H P_rate`` (the correction is ``-K y - D rate``, the rate through ``H``, e.g.
    :func:`rate_filter`)."""
    return stiffness * r.p_y + damping * rate * r.p_rate


def margins(f: np.ndarray, loop: np.ndarray) -> dict[str, float]:
    """Phase margin [deg] at the last gain crossover (|L| falling through 1) and gain margin [dB],
    interpolated in log frequency (NaN where the grid has no such crossing).

    The phase is unwrapped from the lowest frequency, taken there in (-270, 90] deg. The phase
    margin is 180 deg plus the phase at the crossover. Where that is negative but the phase passed
    every -180 deg + k 360 deg below the crossover with |L| < 1 (a resonance, the legs' oil mode,
    lifting |L| over 1 again above the first phase crossover), the locus does not circle -1 and
    the margin is the phase's distance to the nearest such level. The gain margin is the smallest
    -20 log |L| where the phase falls through -180 deg + k 360 deg: above the last gain crossover,
    or below it with |L| < 1 (a crossing with |L| > 1 below the crossover is conditional
    stability, not a margin)."""
    f = np.asarray(f, float)
    lf, mag = np.log10(f), 20.0 * np.log10(np.abs(loop))
    phase = np.degrees(np.unwrap(np.angle(loop)))
    phase -= 360.0 * math.ceil((phase[0] - 90.0) / 360.0)
    out = {'crossover': math.nan, 'phase_margin': math.nan, 'phase_crossover': math.nan, 'gain_margin': math.nan}

    def at(i, a, x):
        return x[i] + a * (x[i + 1] - x[i])
    crossings = []                                    # (index, gain margin [dB], frequency [Hz])
    for j in range(len(f) - 1):
        level = 360.0 * math.floor((phase[j] + 180.0) / 360.0) - 180.0     # the next -180 + k 360 below
        if phase[j] >= level > phase[j + 1]:
            a = (phase[j] - level) / (phase[j] - phase[j + 1])
            crossings.append((j, -at(j, a, mag), 10 ** at(j, a, lf)))
    down = [i for i in range(len(f) - 1) if mag[i] >= 0.0 > mag[i + 1]]
    last = down[-1] if down else -1
    if down:
        a = mag[last] / (mag[last] - mag[last + 1])
        out['crossover'], out['phase_margin'] = 10 ** at(last, a, lf), 180.0 + at(last, a, phase)
        if out['phase_margin'] < 0.0 and all(gm > 0.0 for j, gm, _ in crossings if j < last):
            above = out['phase_margin'] % 360.0        # above the last -180 + k 360 passed
            out['phase_margin'] = min(above, 360.0 - above)
    candidates = [(gm, fc) for j, gm, fc in crossings if j >= last or gm > 0.0]
    if candidates:
        out['gain_margin'], out['phase_crossover'] = min(candidates)
    return out

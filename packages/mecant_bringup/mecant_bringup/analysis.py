"""Read a run's rosbag, compute the scenario metrics and draw the thesis-style figures.

Everything here works from the bag alone (its truth topics included), so
anyone can check a run afterwards: ``scripts/plot_bag.py BAG`` and
``scripts/run_scenario.py`` both use :func:`read_bag`, :data:`METRICS` and
:func:`plot`.
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field

import numpy as np
from rosbags.rosbag2 import Reader

from mecant_config import params
from mecant_config.timing import stamp_ns, to_s

from .bagtypes import typestore

__all__ = ['Series', 'read_bag', 'METRICS', 'evaluate', 'walk_figures', 'plot', 'roll_pitch', 'time_on_ground']

_P = params.load()
ATTITUDE_DEAD_ZONE = _P['body_control.rules_attitude_6'][0]   # the rules' dead zones [rad, m] (4.1.3)
ALTITUDE_DEAD_ZONE = _P['body_control.rules_altitude_6'][0]
NOMINAL_ALTITUDE = _P['machine.nominal_altitude']             # [m] stand_up's target
STEP_WINDOW = 2.5                        # [s] after an altitude step that belongs to it


@dataclass
class Series:
    """The run as arrays over sim time [s]."""

    t: np.ndarray = field(default_factory=lambda: np.zeros(0))            # truth odom times
    altitude: np.ndarray = field(default_factory=lambda: np.zeros(0))     # truth body origin z [m]
    roll: np.ndarray = field(default_factory=lambda: np.zeros(0))         # truth [rad]
    pitch: np.ndarray = field(default_factory=lambda: np.zeros(0))
    xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    body_t: np.ndarray = field(default_factory=lambda: np.zeros(0))       # body/state times
    altitude_ref: np.ndarray = field(default_factory=lambda: np.zeros(0))
    deadman: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    wrench_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wrench: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))  # body force order
    leg_t: dict = field(default_factory=dict)        # leg -> times of leg_N/state
    leg_est: dict = field(default_factory=dict)      # leg -> (n, 3) estimated foot force, body frame
    cmd_t: dict = field(default_factory=dict)
    cmd: dict = field(default_factory=dict)          # leg -> (n, 3) force orders
    true_t: dict = field(default_factory=dict)
    true: dict = field(default_factory=dict)         # leg -> (n, 3) true foot force, base_link
    leg_joints: dict = field(default_factory=dict)   # leg -> (n, 3) s_r, s_v, alpha
    leg_act: dict = field(default_factory=dict)      # leg -> (n, 3) estimated actuator forces
    leg_foot: dict = field(default_factory=dict)     # leg -> (n, 3) foot position, body frame
    support: list = field(default_factory=list)      # per body/state sample: supporting leg ids
    sink_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    sinkage: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    topics: dict = field(default_factory=dict)       # topic -> message count
    diagnostics: list = field(default_factory=list)  # (t, status name, level, message) of every /diagnostics status


def roll_pitch(q) -> tuple[float, float]:
    """Roll and pitch [rad] of a geometry_msgs Quaternion (yaw left out)."""
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
    return roll, pitch


def _instant(topic: str, stamp: int, msg) -> float:
    """A message's time [s]: the simulator's truth at the instant it holds (its header stamp, as the
    offline runner has it), everything else when the bag received it (``stamp`` [ns])."""
    if 'sim/truth' in topic and hasattr(msg, 'header'):
        return to_s(stamp_ns(msg.header.stamp))
    return stamp * 1e-9


def read_bag(path: str | pathlib.Path) -> Series:
    """The topics the metrics and plots need, from a rosbag2 bag (a directory) or split bags."""
    path = pathlib.Path(path)
    parts = [path] if (path / 'metadata.yaml').exists() else sorted(p for p in path.iterdir()
                                                                    if (p / 'metadata.yaml').exists())
    if not parts:
        raise FileNotFoundError(f'{path}: no rosbag2 bag (metadata.yaml) here; a killed recording? '
                                f'run scripts/record.py --recover {path}')
    store = typestore()
    rows: dict[str, list] = {}
    counts: dict[str, int] = {}
    for part in parts:
        with Reader(part) as reader:
            for conn, stamp, raw in reader.messages():
                counts[conn.topic] = counts.get(conn.topic, 0) + 1
                if conn.topic.startswith(('/sim/truth', '/body', '/leg_', 'body', 'leg_', '/diagnostics')) or \
                        'leg_' in conn.topic:
                    msg = store.deserialize_cdr(raw, conn.msgtype)
                    rows.setdefault(conn.topic, []).append((_instant(conn.topic, stamp, msg), msg))
    s = Series(topics=counts)

    def topic(name):
        return rows.get(name, rows.get(name.lstrip('/'), rows.get('/' + name, [])))
    s.diagnostics = [(t, st.name, int(st.level), st.message) for t, m in topic('/diagnostics') for st in m.status]
    odom = topic('/sim/truth/odom')
    if odom:
        s.t = np.array([t for t, _ in odom])
        s.altitude = np.array([m.pose.pose.position.z for _, m in odom])
        rp = np.array([roll_pitch(m.pose.pose.orientation) for _, m in odom])
        s.roll, s.pitch = rp[:, 0], rp[:, 1]
        s.xy = np.array([[m.pose.pose.position.x, m.pose.pose.position.y] for _, m in odom])
    body = topic('/body/state')
    if body:
        s.body_t = np.array([t for t, _ in body])
        s.altitude_ref = np.array([m.altitude_reference for _, m in body])
        s.deadman = np.array([m.deadman for _, m in body])
        s.support = [list(m.support_legs) for _, m in body]
    wrench = topic('/body/wrench_reference')
    if wrench:
        s.wrench_t = np.array([t for t, _ in wrench])
        s.wrench = np.array([[m.wrench.force.x, m.wrench.force.y, m.wrench.force.z,
                              m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z] for _, m in wrench])
    for i in range(1, 7):
        st = topic(f'/leg_{i}/state')
        if st:
            s.leg_t[i] = np.array([t for t, _ in st])
            s.leg_est[i] = np.array([[m.foot_force.x, m.foot_force.y, m.foot_force.z] for _, m in st])
            s.leg_joints[i] = np.array([list(m.joint_position) for _, m in st])
            s.leg_act[i] = np.array([list(m.actuator_force) for _, m in st])
            s.leg_foot[i] = np.array([[m.foot_position.x, m.foot_position.y, m.foot_position.z] for _, m in st])
        cm = topic(f'/leg_{i}/command')
        if cm:
            s.cmd_t[i] = np.array([t for t, _ in cm])
            s.cmd[i] = np.array([[m.force.x, m.force.y, m.force.z] for _, m in cm])
        tf = topic(f'/sim/truth/leg_{i}/foot_force')
        if tf:
            s.true_t[i] = np.array([t for t, _ in tf])
            s.true[i] = np.array([[m.wrench.force.x, m.wrench.force.y, m.wrench.force.z] for _, m in tf])
    sink = topic('/sim/truth/sinkage')
    if sink:
        s.sink_t = np.array([t for t, _ in sink])
        s.sinkage = np.array([list(m.data) for _, m in sink])
    return s


# -- metrics: each returns {name: (value, limit, passed, text)} --------------------------------
def _row(value, limit, ok, text):
    return (float(value), limit, bool(ok), text)


def attitude_recovery(s: Series, settle: float) -> dict:
    """After each disturbance (|attitude| > 2 deg), time from its peak back inside the dead zone (<= 1 s)."""
    out = {}
    for name, a in (('roll', s.roll), ('pitch', s.pitch)):
        after = s.t >= settle
        t, x = s.t[after], np.abs(a[after])
        worst, n, k = 0.0, 0, 0
        while k < len(t):
            if x[k] > math.radians(2.0):
                j = k
                while j < len(t) and x[j] > ATTITUDE_DEAD_ZONE:   # the whole excursion
                    j += 1
                seg = slice(k, j)
                peak = k + int(np.argmax(x[seg]))
                back = t[j] - t[peak] if j < len(t) else math.inf
                worst, n, k = max(worst, back), n + 1, j
            k += 1
        peak_deg = math.degrees(np.max(x)) if len(x) else 0.0
        out[f'{name}_recovery'] = _row(worst, 1.0, n > 0 and worst <= 1.0,
                                       f'{n} disturbance(s), peak {peak_deg:.1f} deg, back in the '
                                       f'{math.degrees(ATTITUDE_DEAD_ZONE):.1f} deg dead zone after {worst:.2f} s')
    return out


def altitude_steps(s: Series, settle: float) -> dict:
    """Each altitude reference step reached (inside the dead zone) without overshooting it far.

    A step is judged over the ``STEP_WINDOW`` after it (or until the next step).
    """
    if not len(s.body_t):
        return {'altitude_steps': _row(math.inf, 0.0, False, 'no body/state in the bag')}
    ref_at = np.interp(s.t, s.body_t, s.altitude_ref)
    steps = np.nonzero(np.abs(np.diff(s.altitude_ref)) > 1e-6)[0]
    worst_over, worst_time = 0.0, 0.0
    for k in steps:
        t0, new, old = s.body_t[k + 1], s.altitude_ref[k + 1], s.altitude_ref[k]
        nxt = s.body_t[steps[steps > k][0] + 1] if np.any(steps > k) else s.t[-1]
        seg = (s.t >= t0) & (s.t < min(nxt, t0 + STEP_WINDOW))   # later disturbances are not the step's
        err = (s.altitude[seg] - new) * np.sign(new - old)     # > 0: beyond the new reference
        inside = np.nonzero(np.abs(s.altitude[seg] - new) <= ALTITUDE_DEAD_ZONE)[0]
        worst_time = max(worst_time, (s.t[seg][inside[0]] - t0) if len(inside) else math.inf)
        worst_over = max(worst_over, float(err.max(initial=0.0)) - ALTITUDE_DEAD_ZONE)
    tail = s.t > max(settle, s.t[-1] - 2.0)
    hold = float(np.max(np.abs(s.altitude[tail] - ref_at[tail]))) if tail.any() else math.inf
    return {'altitude_step_time': _row(worst_time, 3.0, worst_time <= 3.0, f'{len(steps)} step(s) reached after '
                                       f'{worst_time:.2f} s at worst'),
            'altitude_overshoot': _row(max(worst_over, 0.0), 0.01, worst_over <= 0.01,
                                       f'{1e3 * max(worst_over, 0.0):.0f} mm beyond the far side of the dead zone'),
            'altitude_hold': _row(hold, 0.03, hold <= 0.03, f'last 2 s within {1e3 * hold:.0f} mm of the reference')}


def force_sum(s: Series, settle: float) -> dict:
    """After the first second, the sum of estimated vertical leg forces within 10 % of the body force order."""
    if not len(s.wrench_t) or not s.leg_t:
        return {'force_sum': _row(math.inf, 0.1, False, 'no wrench reference / leg states in the bag')}
    t = s.wrench_t[s.wrench_t > max(settle, s.wrench_t[0] + 1.0)]
    est = sum(np.interp(t, s.leg_t[i], s.leg_est[i][:, 2]) for i in s.leg_t)
    order = np.interp(t, s.wrench_t, s.wrench[:, 2])
    err = np.abs(est - order) / np.maximum(np.abs(order), 1.0)
    p95 = float(np.percentile(err, 95))
    return {'force_sum': _row(p95, 0.10, p95 <= 0.10, f'95 % of samples within {100 * p95:.1f} % '
                              f'(mean {100 * err.mean():.1f} %) of the body force order')}


def _window(s: Series, start: float):
    return s.t >= start


def support_release(s: Series, settle: float, release: float = 3.0) -> dict:
    """Altitude sag and attitude after the fork-lift support is released (6.2).

    The altitude is held over the supporting feet (4.1.3), so a foot that
    drops from the fork moves the settled level by the fork height over the
    number of legs; the metric counts how far the body leaves the band
    between the level before the release and the level it settles at.
    """
    before = (s.t > release - 0.5) & (s.t < release)
    after = s.t >= release
    base = float(np.mean(s.altitude[before])) if before.any() else float(s.altitude[after][0])
    final = float(np.mean(s.altitude[s.t > s.t[-1] - 1.0]))
    lo, hi = min(base, final), max(base, final)
    a = s.altitude[after]
    dz = float(max(lo - np.min(a), np.max(a) - hi, 0.0))
    att = math.degrees(max(np.max(np.abs(s.roll[after])), np.max(np.abs(s.pitch[after]))))
    return {'release_altitude': _row(dz, 0.03, dz <= 0.03, f'altitude left [{1e3 * lo:.0f}, {1e3 * hi:.0f}] mm '
                                     f'(before, settled) by {1e3 * dz:.0f} mm (limit 30)'),
            'release_attitude': _row(att, 3.0, att <= 3.0, f'|roll|, |pitch| up to {att:.1f} deg (limit 3)')}


def soft_soil(s: Series, settle: float) -> dict:
    w = _window(s, settle)
    att = math.degrees(max(np.max(np.abs(s.roll[w])), np.max(np.abs(s.pitch[w]))))
    sink = float(np.max(s.sinkage)) if s.sinkage.size else 0.0
    return {'soil_attitude': _row(att, 2.0, att <= 2.0, f'|roll|, |pitch| up to {att:.1f} deg (limit 2)'),
            'soil_sinkage': _row(sink, 0.05, sink >= 0.05, f'deepest foot sank {1e3 * sink:.0f} mm (at least 50)')}


def stand_up(s: Series, settle: float) -> dict:
    final = float(np.mean(s.altitude[s.t > s.t[-1] - 1.0]))
    att = math.degrees(max(abs(s.roll[-1]), abs(s.pitch[-1])))
    miss = abs(final - NOMINAL_ALTITUDE)
    return {'stand_altitude': _row(miss, 0.03, miss <= 0.03,
                                   f'final altitude {final:.3f} m ({NOMINAL_ALTITUDE:.2f} wanted)'),
            'stand_level': _row(att, 2.0, att <= 2.0, f'final |roll|, |pitch| {att:.1f} deg')}


def attitude_hold(s: Series, settle: float) -> dict:
    w = _window(s, settle)
    att = math.degrees(max(np.max(np.abs(s.roll[w])), np.max(np.abs(s.pitch[w]))))
    moved = float(np.max(np.linalg.norm(s.xy[w] - s.xy[w][0], axis=1)))
    return {'motion_attitude': _row(att, 3.0, att <= 3.0, f'|roll|, |pitch| up to {att:.1f} deg while the body '
                                    f'moved up to {1e3 * moved:.0f} mm')}


def reach_stop(s: Series, settle: float, reach: float = 0.28, rest: float = 1.0) -> dict:
    """Motion mode with the stick held: the body, level (<= 3 deg), travels no further than the feet's
    working volume allows (``reach``: gait.cwv_radius, plus 20 mm) and is at rest (< 10 mm/s) over
    the last ``rest`` seconds the dead-man is held."""
    w = _window(s, settle)
    att = math.degrees(max(np.max(np.abs(s.roll[w])), np.max(np.abs(s.pitch[w]))))
    travel = float(np.max(np.linalg.norm(s.xy[w] - s.xy[w][0], axis=1)))
    held = s.body_t[s.deadman] if len(s.body_t) else np.zeros(0)
    end = float(held[-1]) if len(held) else float(s.t[-1])
    last = (s.t >= end - rest) & (s.t <= end)
    speed = float(np.linalg.norm(s.xy[last][-1] - s.xy[last][0]) / rest) if last.sum() > 1 else math.inf
    return {'reach_travel': _row(travel, reach + 0.02, travel <= reach + 0.02,
                                 f'the body moved {1e3 * travel:.0f} mm over its fixed feet'),
            'reach_level': _row(att, 3.0, att <= 3.0, f'|roll|, |pitch| up to {att:.1f} deg'),
            'reach_rest': _row(speed, 0.01, speed <= 0.01, f'{1e3 * speed:.1f} mm/s over the last {rest:g} s of the '
                               'held stick')}


def utility_pull(s: Series, settle: float) -> dict:
    """Steady pull within 10 % of the operator's reference; released dead-man: < 10 % within 0.5 s."""
    legs = [i for i in s.true_t]
    t = s.wrench_t
    # the body pulls the rope with what the ground gives its feet (body static): compare with the order
    pull = sum(np.interp(t, s.true_t[i], s.true[i][:, 0]) for i in legs)
    order = s.wrench[:, 0]
    held = np.interp(t, s.body_t, s.deadman.astype(float)) > 0.5
    steady = held & (t > t[held][0] + 2.0) if held.any() else held
    if not steady.any():
        return {'utility_pull': _row(math.inf, 0.1, False, 'dead-man never held for 2 s')}
    rel = float(np.mean(np.abs(pull[steady] - order[steady])) / max(np.mean(np.abs(order[steady])), 1.0))
    out = {'utility_pull': _row(rel, 0.10, rel <= 0.10, f'pull {np.mean(pull[steady]):.0f} N for a reference of '
                                f'{np.mean(order[steady]):.0f} N')}
    release = np.nonzero(held[:-1] & ~held[1:])[0]
    if len(release):
        t0 = t[release[0] + 1]
        ref = np.mean(order[steady])
        low = np.nonzero((t > t0) & (np.abs(order) < 0.1 * abs(ref)))[0]
        dt = float(t[low[0]] - t0) if len(low) else math.inf
        out['utility_release'] = _row(dt, 0.5, dt <= 0.5, f'force order below 10 % {dt:.2f} s after release')
    return out


BELLY_CLEARANCE = 0.03   # [m] body origin within this of its lying altitude counts as a belly contact
LOADED = 500.0           # [N] feet carrying at least this count for the tangential/normal ratio
TOUCHDOWN = 0.1          # [s] a foot's first this long on the ground is its touch-down, reported apart: the
                         # leg is position-controlled until the body controller has seen the contact
                         # (40 ms sensor period + 33 ms body cycle + the servo's)
GROUND = 50.0            # [N] a foot carrying more than this is on the ground


def time_on_ground(t: np.ndarray, fn: np.ndarray) -> np.ndarray:
    """Seconds each foot has been on the ground at each sample (legs, n); -1 in the air."""
    out = np.full(fn.shape, -1.0)
    for k, f in enumerate(fn):
        on = f > GROUND
        start = np.where(on & ~np.r_[False, on[:-1]], np.arange(len(f)), 0)
        since = np.maximum.accumulate(start)
        out[k, on] = t[on] - t[since[on]]
    return out


def slip_ratios(t: np.ndarray, forces: np.ndarray) -> tuple[float, float]:
    """Maximum |F_t| / F_n of the feet (``forces``: legs, n, 3 over times ``t``) carrying ``LOADED``
    or more: of the supporting feet (on the ground for ``TOUCHDOWN`` or longer), and of all."""
    fn = forces[:, :, 2]
    ratio = np.linalg.norm(forces[:, :, :2], axis=2) / np.maximum(fn, 1.0)
    loaded = fn >= LOADED
    supporting = loaded & (time_on_ground(t, fn) >= TOUCHDOWN)
    return (float(np.max(ratio[supporting])) if supporting.any() else 0.0,
            float(np.max(ratio[loaded])) if loaded.any() else 0.0)


def walk_figures(s: Series, settle: float, belly_altitude: float = 0.40) -> dict[str, float]:
    """The walking figures (docs/WALKING.md) from the truth topics and leg states (after ``settle``).

    RMS and maximum |roll|, |pitch| [deg]; RMS altitude error [m]; mean
    interaction force sum_i |F_h,i| - |sum_i F_h,i| [N] (horizontal force the
    feet spend against each other); actuator energy sum of integral |F v| over
    the 18 actuators [J] (Eq. 8); maximum tangential/normal ratio of loaded
    feet on the ground for ``TOUCHDOWN`` or longer (slip risk of the support)
    and including touch-downs; belly contacts; achieved speed while the
    dead-man is held [m/s].
    """
    w = s.t >= settle
    t = s.t[w]
    out = {'rms_roll': math.degrees(float(np.sqrt(np.mean(s.roll[w] ** 2)))),
           'rms_pitch': math.degrees(float(np.sqrt(np.mean(s.pitch[w] ** 2)))),
           'max_attitude': math.degrees(float(max(np.max(np.abs(s.roll[w])), np.max(np.abs(s.pitch[w])))))}
    ref = np.interp(t, s.body_t, s.altitude_ref) if len(s.body_t) else np.full(len(t), NOMINAL_ALTITUDE)
    out['altitude_error'] = float(np.sqrt(np.mean((s.altitude[w] - ref) ** 2)))
    low = s.altitude[w] < belly_altitude + BELLY_CLEARANCE
    out['belly_contacts'] = float(np.sum(low[1:] & ~low[:-1]) + (1 if len(low) and low[0] else 0))
    walk = w.copy()       # the speed is over the time the operator asks to walk (dead-man held)
    if len(s.body_t) and s.deadman.any():
        held = s.body_t[s.deadman]
        walk &= (s.t >= held[0]) & (s.t <= held[-1])
    tw = s.t[walk]
    dist = float(np.linalg.norm(s.xy[walk][-1] - s.xy[walk][0])) if walk.sum() > 1 else 0.0
    out['speed'] = dist / max(1e-9, tw[-1] - tw[0]) if len(tw) > 1 else 0.0
    legs = [i for i in range(1, 7) if i in s.true]
    if legs:
        n = min(len(s.true[i]) for i in legs)
        tt = s.true_t[legs[0]][:n]
        f = np.stack([s.true[i][:n] for i in legs])[:, tt >= settle]          # (legs, n, 3)
        h = f[:, :, :2]
        out['interaction_force'] = float(np.mean(np.linalg.norm(h, axis=2).sum(0) - np.linalg.norm(h.sum(0), axis=1)))
        out['max_slip_ratio'], out['touchdown_slip_ratio'] = slip_ratios(tt[tt >= settle], f)
    energy = 0.0
    for i in s.leg_joints:
        lt = s.leg_t[i]
        k = lt >= settle
        if k.sum() < 2:
            continue
        v = np.diff(s.leg_joints[i][k], axis=0) / np.diff(lt[k])[:, None]
        energy += float(np.sum(np.abs(s.leg_act[i][k][1:] * v) * np.diff(lt[k])[:, None]))
    out['energy'] = energy
    return out


def walking(s: Series, settle: float) -> dict:
    """No fall and no belly contact; the figures of :func:`walk_figures` printed alongside."""
    f = walk_figures(s, settle)
    text = (f'RMS roll {f["rms_roll"]:.2f} deg, pitch {f["rms_pitch"]:.2f} deg, max {f["max_attitude"]:.1f} deg; '
            f'altitude RMS {1e3 * f["altitude_error"]:.0f} mm; interaction {f.get("interaction_force", 0):.0f} N; '
            f'energy {f["energy"] / 1e3:.1f} kJ; speed {f["speed"]:.3f} m/s')
    return {'belly_contacts': _row(f['belly_contacts'], 0.0, f['belly_contacts'] == 0 and f['max_attitude'] < 20,
                                   text)}


def walk_speed(s: Series, settle: float) -> dict:
    v = walk_figures(s, settle)['speed']
    return {'walk_speed': _row(v, 0.1, v >= 0.1, f'{v:.3f} m/s over the ground (at least 0.1)')}


def slip_ratio(s: Series, settle: float) -> dict:
    f = walk_figures(s, settle)
    r = f.get('max_slip_ratio', math.inf)
    return {'max_slip_ratio': _row(r, 0.4, r < 0.4, f'max |F_t| / F_n {r:.2f} of supporting feet carrying '
                                   f'>= {LOADED:.0f} N ({f.get("touchdown_slip_ratio", math.inf):.2f} including '
                                   f'the first {1e3 * TOUCHDOWN:.0f} ms of a touch-down)')}


def walk_attitude(s: Series, settle: float) -> dict:
    a = walk_figures(s, settle)['max_attitude']
    return {'walk_attitude': _row(a, 3.0, a <= 3.0, f'|roll|, |pitch| up to {a:.1f} deg (limit 3)')}


METRICS = {'walking': walking, 'walk_speed': walk_speed, 'slip_ratio': slip_ratio, 'walk_attitude': walk_attitude,
           'attitude_recovery': attitude_recovery, 'altitude_steps': altitude_steps, 'force_sum': force_sum,
           'support_release': support_release, 'soft_soil': soft_soil, 'stand_up': stand_up,
           'attitude_hold': attitude_hold, 'reach_stop': reach_stop,
           'utility_pull': utility_pull}


def evaluate(s: Series, names: list[str], settle: float) -> dict:
    out = {}
    for n in names:
        out.update(METRICS[n](s, settle))
    return out


def plot(s: Series, out_dir: pathlib.Path, title: str = '') -> list[pathlib.Path]:
    """Figs. 80-83 style PNGs: altitude, force order vs leg forces, attitude with torques, leg orders, est vs true."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = []

    def save(fig, name):
        fig.tight_layout()
        p = out_dir / name
        fig.savefig(p, dpi=100)
        plt.close(fig)
        files.append(p)

    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(s.t, s.altitude, label='altitude (truth)')
    if len(s.body_t):
        ax[0].step(s.body_t, s.altitude_ref, where='post', ls='--', label='reference')
    ax[0].set_ylabel('altitude [m]')
    ax[0].legend()
    ax[0].set_title(f'{title} — Fig. 80: altitude and body force order')
    if len(s.wrench_t):
        ax[1].plot(s.wrench_t, s.wrench[:, 2], label='body force order F_z')
    if s.leg_t:
        t = s.wrench_t if len(s.wrench_t) else next(iter(s.leg_t.values()))
        est = sum(np.interp(t, s.leg_t[i], s.leg_est[i][:, 2]) for i in s.leg_t)
        ax[1].plot(t, est, label='sum of estimated leg forces')
    ax[1].set_ylabel('force [N]')
    ax[1].set_xlabel('time [s]')
    ax[1].legend()
    for a in ax:
        a.grid(alpha=0.3)
    save(fig, 'fig80_altitude_force.png')

    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for a, name, x, k in ((ax[0], 'roll', s.roll, 3), (ax[1], 'pitch', s.pitch, 4)):
        a.plot(s.t, np.degrees(x), label=f'{name} (truth) [deg]')
        a.axhspan(-math.degrees(ATTITUDE_DEAD_ZONE), math.degrees(ATTITUDE_DEAD_ZONE), color='g', alpha=0.1)
        if len(s.wrench_t):
            b = a.twinx()
            b.plot(s.wrench_t, s.wrench[:, k], 'r', alpha=0.5, label='correcting torque [N m]')
            b.set_ylabel('torque order [N m]')
        a.set_ylabel(f'{name} [deg]')
        a.grid(alpha=0.3)
    ax[0].set_title(f'{title} — Figs. 81-82: attitude and correcting torques')
    ax[1].set_xlabel('time [s]')
    save(fig, 'fig81_82_attitude.png')

    fig, ax = plt.subplots(figsize=(9, 4))
    for i in sorted(s.cmd_t):
        ax.plot(s.cmd_t[i], s.cmd[i][:, 2], label=f'leg {i}')
    ax.set_title(f'{title} — Fig. 83: vertical leg force orders')
    ax.set_xlabel('time [s]')
    ax.set_ylabel('F_z order [N]')
    ax.legend(ncol=6, fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, 'fig83_leg_orders.png')

    fig, axes = plt.subplots(3, 2, figsize=(10, 7), sharex=True)
    for i, a in zip(range(1, 7), axes.T.ravel()):
        if i in s.leg_t:
            a.plot(s.leg_t[i], s.leg_est[i][:, 2], label='estimated (pressures)')
        if i in s.true_t:
            a.plot(s.true_t[i], s.true[i][:, 2], label='true (simulator)', alpha=0.7)
        a.set_title(f'leg {i}', fontsize=9)
        a.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f'{title} — estimated vs true vertical foot forces [N]')
    save(fig, 'estimated_vs_true.png')
    return files

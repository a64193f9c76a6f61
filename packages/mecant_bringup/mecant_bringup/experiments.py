"""The thesis's actuator experiments on the bench (Figs. 40-46, 53, 60-65, 67-72).

Each runs on the actuator the thesis ran it on: Fig. 65 (and the unloaded speed
of 5.4.2) on MECANT I's, the others on the test leg's (120 bar, Table 1's third
column: :func:`mecant_config.params.test_leg`, applied here).

The bench steps the model at the simulator's physics step (``sim.physics_period``,
1 ms) unless an experiment is given ``dt``: :func:`convergence` shows every figure
within 3 % of its value at a quarter of that step (the thesis's 2 ms is not:
stick-slip and the flow reversal differ by up to 17 %).

Each function runs one experiment and returns its recorded arrays plus the
figures the thesis reports; ``scripts/hydraulics_figures.py`` prints and
plots them, the tests check them, ``scripts/tune_pi.py`` optimises on them.
Pure numpy.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from mecant_config.params import test_leg
from mecant_config.timing import delays
from mecant_leg_ctrl.force_control import estimate_force, make_controller, make_feedforward, performance_index

from mecant_sim.bench import ActuatorBench, Load, ground_load, lifted_body_load
from mecant_sim.hydraulics import ActuatorParams, chamber_rates

__all__ = ['force_loop', 'fig40_lift', 'fig44_open_loop', 'fig65_step', 'fig67_sequence', 'leg_in_air',
           'step_metrics', 'compare_controllers', 'unloaded_speed', 'blocked_port_swing', 'convergence',
           'FIG67_SEQUENCE', 'FIG70_SEQUENCE', 'FIG71_SEQUENCE', 'THESIS_TABLE3', 'fig53_square', 'seeded_sequence',
           'feedforward_over_sequences', 'blocked_voltage', 'fig45_sine', 'delayed_step', 'without_stick_slip',
           'body_give']

VERTICAL = 1


def _areas(a: ActuatorParams):
    return a.area_a[0], a.area_b[0]


def force_loop(p: dict, reference: Callable[[float], float], kind: str | None = None, feedforward=None,
               axis: int = VERTICAL, x_ref: float | None = None, record: list | None = None):
    """A bench controller: Eq. 72 estimate -> (feedforward) -> force controller.

    ``record`` (if given) collects (t, reference, compensated reference, estimate).
    """
    a = ActuatorParams.from_params(p, axes=(axis,))
    area_a, area_b = _areas(a)
    ctrl = make_controller(kind or p['leg_control.controller'], p, axes=(axis,))
    ff = make_feedforward(p, axes=(axis,)) if feedforward else None
    dt = p['leg_control.servo_period']

    def step(t, now, prev):
        est = estimate_force(now.pa, now.pb, prev.pa, prev.pb, area_a, area_b)
        ref = reference(t)
        comp = ff.update(t, [ref], [now.v])[0] if ff else ref
        if record is not None:
            record.append((t, ref, comp, est))
        return float(ctrl.update([comp], [est], [now.x], [now.x if x_ref is None else x_ref], dt)[0])

    step.controller = ctrl
    return step


def _bench(p, load, x0, force0, axis=VERTICAL, dt=None, **kw):
    a = ActuatorParams.from_params(p, axes=(axis,))
    return ActuatorBench(a, load, x0=x0, force0=force0, servo=p['leg_control.servo_period'],
                         dt=p['sim.physics_period'] if dt is None else dt, **kw)


def _record(rec):
    t, ref, comp, est = (np.array(c) for c in zip(*rec))
    return {'servo_t': t, 'servo_ref': ref, 'servo_comp': comp, 'servo_est': est}


def fig40_lift(p: dict, duration: float = 5.0, dt: float | None = None, p_gain: float = 5e-5,
               i_gain: float = 4e-3) -> dict:
    """Figs. 40-42: a vertical actuator lifts the body with 600 N extra (ref 3 347 N).

    As in 5.1.2: piston from 60 mm; the carried mass grows linearly from its
    normal share (2 747 N) to double between 63 and 76 mm; 40 ms servo (the
    thesis stepped its model at 2 ms, the bench at its converged step), a PI
    with *constant* gains (``p_gain``, ``i_gain``: small P, a strong I, as
    the thesis's simulation), viscous friction 2 000 N/(m/s),
    no leakage; the carrying pressure starts too low (800 N short) with the
    larger chamber near tank pressure. On the test leg ("the case simulated resembled the case of
    the test leg and the body it could have carried"). ``estimate_at_2s``: the estimate where the
    thesis's figure ends; ``final_estimate`` at ``duration``.
    """
    weight, ref = 2747.0, 3347.0
    pp = dict(test_leg(p), **{'leg_control.pi_p_gain': p_gain,
                    'leg_control.pi_table_gain': [i_gain] * len(p['leg_control.pi_table_force']),
                    'hydraulics.viscous_friction': [2000.0, 2000.0, p['hydraulics.viscous_friction'][2]],
                    'hydraulics.leakage': 0.0})
    rec = []
    bench = _bench(pp, lifted_body_load(0.06, weight, 0.063, 0.076), 0.06, weight - 800.0, dt=dt, pb0=2e5)
    out = bench.run(force_loop(pp, lambda t: ref, 'pi', record=rec), duration)
    out.update(_record(rec), reference=ref)
    # the reference is met where the opposing force equals it (5.1.2)
    out['final_estimate'] = float(np.mean(out['servo_est'][-5:]))
    out['estimate_at_2s'] = float(np.mean(out['servo_est'][out['servo_t'] < 2.0][-5:]))
    out['final_position'] = float(out['x'][-1])
    out['equilibrium_position'] = 0.063 + (0.076 - 0.063) * (ref - weight) / weight
    out['peak_estimate'] = float(out['servo_est'].max())
    vapour = pp['hydraulics.vapour_pressure']
    out['cavitation_time'] = float(np.sum(np.minimum(out['pa'], out['pb']) <= vapour + 1e3) * bench.dt)
    out['min_pressure'] = float(min(out['pa'].min(), out['pb'].min()))
    # flow reversal: the valve voltage changes sign beyond the underlap (oil flows the other way)
    u = out['u'][np.abs(out['u']) > pp['hydraulics.valve_underlap']]
    out['flow_reversals'] = int(np.sum(np.diff(np.sign(u)) != 0))
    return out


def fig44_open_loop(p: dict, start_force: float = 1000.0, step: float = 0.03, duration: float = 20.0,
                    dt: float | None = None) -> dict:
    """Fig. 44: "a sudden change of the valve control voltage from 20 to 50 mV after a supporting
    contact was reached": ~4 s first-order rise.

    The step is the thesis's +30 mV, from the voltage at which the foot, on rigid ground, supports
    ``start_force`` (:func:`blocked_voltage`): on our valve 20 mV would hold the foot pulling on the
    ground. On the test leg.
    """
    p = test_leg(p)
    settle = 15.0
    before = blocked_voltage(p, start_force)
    bench = _bench(p, Load(x0=0.1), 0.1, start_force, dt=dt)
    out = bench.run(lambda t, n, pv: before if t < settle else before + step, settle + duration)
    t, f = out['t'], out['true']
    i0 = np.searchsorted(t, settle)
    f0, f1 = f[i0 - 1], f[-1]
    frac = (f[i0:] - f0) / (f1 - f0)
    out['tau'] = float(t[i0 + int(np.argmax(frac >= 1 - np.exp(-1)))] - settle)
    out['step_from'], out['step_to'], out['voltage_from'] = float(f0), float(f1), float(before)
    return out


def without_stick_slip(p: dict) -> dict:
    """The parameters with no stiction and no Coulomb friction (the viscous friction kept)."""
    return dict(p, **{'hydraulics.stiction_friction': [0.0] * 3, 'hydraulics.coulomb_friction': [0.0] * 3})


def _phasor(t, y, freq):
    """Amplitude and phase [rad] of ``y``'s component at ``freq`` (least squares on a sine, a cosine,
    a constant and a ramp: the force still creeps with Fig. 44's 4 s rise)."""
    w = 2 * math.pi * freq
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t), t])
    (s, c, _, _), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(math.hypot(s, c)), float(math.atan2(c, s))


def fig45_sine(p: dict, freq: float = 0.5, bias: float | None = 0.4, amplitude: float = 0.2, cycles: int = 4,
               start_force: float = 1000.0, support: tuple[float, float] | None = None,
               friction: bool = True) -> dict:
    """Figs. 45-46: the open valve driven by "a sinusoidal voltage with a 400 mV bias and a 200 mV
    amplitude" at ``freq`` (0.5 and 2.0 Hz) after supporting contact; the thesis saw the measured
    (ankle) force about 90 degrees behind the estimate. On the test leg, locked to its pedestal:
    rigid, or with ``support`` = (mass [kg], stiffness [N/m], both in piston units) a pedestal
    that yields (Fig. 60: "partly lifted by the leg, because it was not attached to the floor").

    ``bias=None`` centres the sine on the voltage at which the foot supports ``start_force``
    (:func:`blocked_voltage`), inside the valve's swing; ``friction=False`` removes the
    stick-slip (stiction and Coulomb friction), to show what the lag is made of.

    Returns the amplitudes of the estimate and of the ankle force at ``freq`` over the last two
    cycles, the ankle's phase lag behind the estimate [deg] and the estimate's range.
    """
    p = test_leg(p) if friction else without_stick_slip(test_leg(p))
    settle = 15.0
    before = blocked_voltage(p, start_force)
    bias = before if bias is None else bias
    if support is None:
        bench = _bench(p, Load(x0=0.1), 0.1, start_force)
    else:
        mass, stiffness = support
        bench = _bench(p, Load(x0=0.1, mass=mass, force=lambda x, v: -stiffness * (x - 0.1) - 2.0e3 * v), 0.1, 0.0)
    duration = settle + cycles / freq
    out = bench.run(lambda t, now, prev: before if t < settle else
                    bias + amplitude * math.sin(2 * math.pi * freq * (t - settle)), duration)
    out['estimate'] = out['force']        # p_a A_a - p_b A_b (Eq. 72) at every model step
    tail = out['t'] >= duration - 2.0 / freq
    t = out['t'][tail] - settle
    (amp_est, ph_est), (amp_true, ph_true) = (_phasor(t, out[k][tail], freq) for k in ('estimate', 'true'))
    out['amplitude_estimate'], out['amplitude_true'] = amp_est, amp_true
    lag = float(np.degrees((ph_est - ph_true) % (2 * math.pi)))
    out['lag_deg'] = lag if lag <= 180.0 else lag - 360.0
    out['estimate_range'] = (float(out['estimate'][tail].min()), float(out['estimate'][tail].max()))
    return out


def step_metrics(t, value, ref_from, ref_to, t_step, band=0.05) -> dict:
    """Step response figures after ``t_step``.

    reach: first time within ``band`` of the new reference (the thesis's
    "reaches the reference value in 100 ms", Fig. 65); settle: time after
    which it stays within; overshoot relative to the step; RMS error;
    oscillation: standard deviation over the last 40 %.
    """
    t, value = np.asarray(t), np.asarray(value)
    after = t >= t_step
    span = ref_to - ref_from
    err = value[after] - ref_to
    outside = np.abs(err) > band * abs(ref_to)
    reach = float(t[after][np.argmin(outside)] - t_step) if not outside.all() else np.inf
    settle = t[after][np.nonzero(outside)[0][-1] + 1] - t_step if outside.any() and not outside[-1] else (
        0.0 if not outside.any() else np.inf)
    tail = value[after][t[after] > t_step + 0.6 * (t[-1] - t_step)]
    return {'reach': reach, 'settle': float(settle),
            'overshoot': float(max(0.0, np.max((value[after] - ref_to) * np.sign(span))) / abs(span)),
            'rms': float(np.sqrt(np.mean(err ** 2))),
            'oscillation': float(np.std(tail))}


def fig65_step(p: dict, kind: str | None = None, ref_from: float = 1000.0, ref_to: float = 6000.0,
               t_step: float = 1.0, duration: float = 2.5, feedforward: bool | None = None,
               pressure_noise: float = 0.0, seed: int = 0, dt: float | None = None,
               support: tuple[float, float] | None = None) -> dict:
    """Fig. 65: a vertical actuator of the standing machine stepped 1 000 -> 6 000 N.

    The foot is on the ground under the heavy body: a fixed support behind the
    leg spring, or with ``support`` = (mass [kg], stiffness [N/m], piston units)
    a body that gives under the leg (:func:`body_give`). Returns settle times
    (within 5 %) of the estimate and of the true (ankle) force, and the overshoot.
    """
    ff = p['leg_control.friction_feedforward'] if feedforward is None else feedforward
    rec = []
    x0 = 0.1 + ref_from / p['hydraulics.leg_stiffness'][1]
    load = Load(x0=0.1) if support is None else Load(
        x0=0.1, mass=support[0], force=lambda x, v: -support[1] * (x - 0.1) - ref_from)
    bench = _bench(p, load, x0, ref_from, pressure_noise=pressure_noise, seed=seed, dt=dt)
    ref = lambda t: ref_from if t < t_step else ref_to  # noqa: E731
    out = bench.run(force_loop(p, ref, kind, ff, x_ref=x0, record=rec), duration)   # x_ref: nominal position
    out.update(_record(rec))
    out['estimate'] = step_metrics(out['servo_t'], out['servo_est'], ref_from, ref_to, t_step)
    out['truth'] = step_metrics(out['t'], out['true'], ref_from, ref_to, t_step)
    # the ankle sampled as the estimate is (at the servo instants), for a like-for-like lag
    ankle = np.interp(out['servo_t'], out['t'], out['true'])
    out['truth_sampled'] = step_metrics(out['servo_t'], ankle, ref_from, ref_to, t_step)
    return out


def body_give(p: dict, leg: int = 3) -> tuple[float, float]:
    """The standing body under one foot with the other five legs locked (valves closed, as the
    inactive legs of Figs. 62-63): (mass [kg], stiffness [N/m]) in the vertical piston's units.

    Each locked leg is its cylinder's oil (both chambers, with the hose compliance) in series with
    the leg spring, reduced to its foot by the vertical magnification ``k_v``; the rigid body
    (mass, roll and pitch inertia) on those five springs, seen at ``leg``'s foot, is scaled back."""
    a = ActuatorParams.from_params(p, axes=(VERTICAL,))
    area_a, area_b = _areas(a)
    oil = (area_a ** 2 + area_b ** 2) / (a.hose_volume / a.bulk + a.hose_c[0])
    piston = 1.0 / (1.0 / oil + 1.0 / a.k_leg[0])
    kv2 = p['leg.k_v'] ** 2
    feet = np.asarray(p['machine.nominal_feet'], float).reshape(6, 3)
    row = lambda f: np.array([1.0, f[1], -f[0]])     # noqa: E731  z, roll, pitch of a vertical foot force
    stiff = sum(piston / kv2 * np.outer(row(f), row(f)) for i, f in enumerate(feet, start=1) if i != leg)
    inertia = np.diag([p['machine.mass'], *p['machine.inertia'][:2]])
    j = row(feet[leg - 1])
    return kv2 / float(j @ np.linalg.solve(inertia, j)), kv2 / float(j @ np.linalg.solve(stiff, j))


def delayed_step(p: dict, delay: float, predictor: bool = True, ref_from: float = 3000.0, ref_to: float = 3200.0,
                 stiffness: float | None = None, t_step: float = 1.0, duration: float = 2.5) -> dict:
    """The vertical PI force loop of the standing machine (as :func:`fig65_step`) with ``delay`` [s] on
    both leg-side hops (sensors -> leg, leg -> valve), with or without its dead-time predictor,
    behind the leg spring or a softer ``stiffness`` [N/m, piston units] (a foot on soft soil).

    Returns the step's metrics (the ankle force, within 5 %) and the ankle force's peak-to-peak
    over the last second (a limit cycle shows there)."""
    p = dict(p, **delays(delay, ('sensor', 'valve')))
    if not predictor:
        p['leg_control.predictor_rate'] = [0.0, 0.0, 0.0]
    if stiffness is not None:
        p['hydraulics.leg_stiffness'] = [p['hydraulics.leg_stiffness'][0], stiffness, p['hydraulics.leg_stiffness'][2]]
    x0 = 0.1 + ref_from / p['hydraulics.leg_stiffness'][1]
    bench = _bench(p, Load(x0=0.1), x0, ref_from, sensor_delay=delay, valve_delay=delay)
    out = bench.run(force_loop(p, lambda t: ref_from if t < t_step else ref_to, 'pi', False, x_ref=x0), duration)
    tail = out['true'][out['t'] > duration - 1.0]
    return {'step': step_metrics(out['t'], out['true'], ref_from, ref_to, t_step),
            'peak_to_peak': float(tail.max() - tail.min())}


# Figs. 67-68: a repeatable reference sequence (time [s], reference [N]) of
# large and small changes in the test leg's range.
FIG67_SEQUENCE = ((0.0, 1000.0), (2.0, 2000.0), (4.0, 2400.0), (6.0, 2000.0), (8.0, 700.0), (10.0, 1900.0),
                  (12.0, 1500.0), (14.0, 3000.0), (16.0, 2600.0), (18.0, 1000.0))


#: Fig. 70: the reference "1900 N or 700 N" (5.4.1), held 2 s each.
FIG70_SEQUENCE = tuple((2.0 * k, 1900.0 if k % 2 == 0 else 700.0) for k in range(10))
#: Figs. 71-72: "small forces and changes" (5.4.1): levels of 200-500 N, changes of 50-250 N.
FIG71_SEQUENCE = ((0.0, 300.0), (2.0, 400.0), (4.0, 250.0), (6.0, 450.0), (8.0, 350.0), (10.0, 200.0),
                  (12.0, 300.0), (14.0, 500.0), (16.0, 400.0), (18.0, 250.0))

#: The thesis's own Table 3 (5.4.1), in the YAML's layout (``leg_control.ff_*``).
THESIS_TABLE3 = {'leg_control.ff_small_change': [-190.0, 250.0, -120.0, 220.0, 25.0, 400.0, 100.0, 450.0],
                 'leg_control.ff_large_change': [-80.0, -570.0, 420.0, -540.0, 370.0, 25.0, 375.0, 550.0]}


def seeded_sequence(seed: int, changes: int = 10, hold: float = 2.0, low: float = 700.0,
                    high: float = 3000.0) -> tuple:
    """A reference sequence like Figs. 67-68's: ``changes`` levels held ``hold`` s each, drawn
    uniformly in [``low``, ``high``] N (the test leg's range) from ``seed``: large and small changes."""
    rng = np.random.default_rng(seed)
    return tuple((k * hold, float(np.round(rng.uniform(low, high), -1))) for k in range(changes))


def feedforward_over_sequences(p: dict, seeds, tables: dict[str, dict]) -> dict[str, np.ndarray]:
    """The friction feedforward's cut of the mean absolute error (1 - MAE on / MAE off) on each seeded
    sequence, per Table 3 (``tables``: name -> parameter overrides, {} for the YAML's own)."""
    cuts = {name: [] for name in tables}
    for seed in seeds:
        seq = seeded_sequence(seed)
        off = fig67_sequence(p, False, sequence=seq)['mae']
        for name, table in tables.items():
            cuts[name].append(1.0 - fig67_sequence(dict(p, **table), True, sequence=seq)['mae'] / off)
    return {name: np.array(c) for name, c in cuts.items()}


def fig67_sequence(p: dict, feedforward: bool, kind: str = 'pi', sequence=FIG67_SEQUENCE,
                   duration: float = 20.0, dt: float | None = None) -> dict:
    """Figs. 67-68: the same reference sequence with and without friction feedforward.

    The leg is locked to its pedestal (fixed support, 5.4.1). Returns the mean
    absolute error of the true force (the thesis's 237.7 vs 189.1). On the test leg.
    """
    p = test_leg(p)
    times = np.array([s[0] for s in sequence])
    values = np.array([s[1] for s in sequence])
    ref = lambda t: float(values[np.searchsorted(times, t, side='right') - 1])  # noqa: E731
    rec = []
    x0 = 0.1 + values[0] / p['hydraulics.leg_stiffness'][1]
    bench = _bench(p, Load(x0=0.1), x0, values[0], dt=dt)
    out = bench.run(force_loop(p, ref, kind, feedforward, record=rec), duration)
    out.update(_record(rec))
    out['ref'] = np.array([ref(t) for t in out['t']])
    out['mae'] = float(np.mean(np.abs(out['true'] - out['ref'])))
    return out


def fig53_square(p: dict, high: float = 2000.0, low: float = 1000.0, hold: float = 2.0,
                 changes: int = 10) -> dict:
    """Fig. 53: square-wave references of 2 000 and 1 000 N under the PI, no feedforward: the mean
    of the measured (ankle) force less the estimate, at the servo instants, on each plateau [N]
    (5.3.2: "the measured forces exceed the estimated forces, but follow the force reference")."""
    seq = tuple((hold * k, high if k % 2 == 0 else low) for k in range(changes))
    r = fig67_sequence(p, False, sequence=seq, duration=hold * changes)
    ankle = np.interp(r['servo_t'], r['t'], r['true'])
    return {level: {'ankle_minus_estimate': float(np.mean((ankle - r['servo_est'])[r['servo_ref'] == level])),
                    'ankle_minus_reference': float(np.mean(ankle[r['servo_ref'] == level] - level))}
            for level in (high, low)}


def leg_in_air(p: dict, ref: float = 3300.0, gap: float = 0.06, duration: float = 3.0,
               dt: float | None = None) -> dict:
    """Figs. 60-63: force control started with the foot in the air ``gap`` [piston m] above ground.

    The leg (its weight pulling down, +x) moves towards the ground at up to
    the valve's speed, the integral clamped; after contact the force settles.
    The thesis gives no gap; 60 mm (240 mm at the foot) is enough for the leg to
    reach its top speed before it lands (at 30 mm it still accelerates; the top
    speed is the same at 100 mm). On the test leg (Figs. 60-61; Figs. 62-63 are
    MECANT I's).
    """
    p = test_leg(p)
    k_v = abs(p['leg.k_v'])
    mass = p['leg.mass'] * k_v ** 2                    # foot-side mass in piston units
    load = ground_load(0.05, mass, p['leg.mass'] * p['machine.gravity'] / k_v, 0.05 + gap, 2.0e7, 4.0e4)
    rec = []
    bench = _bench(p, load, 0.05, 0.0, dt=dt)
    step = force_loop(p, lambda t: ref, 'pi', record=rec)
    out = bench.run(step, duration)
    out.update(_record(rec))
    contact = np.nonzero(out['x_load'] > 0.05 + gap)[0]
    out['contact_time'] = float(out['t'][contact[0]]) if contact.size else np.inf
    out['max_speed'] = float(out['v'].max())
    out['final_true'] = float(np.mean(out['true'][-50:]))
    return out


def compare_controllers(p: dict, steps=((1000.0, 3000.0), (3000.0, 1000.0), (2000.0, 6000.0)),
                        kinds=('pi', 'compliance', 'fuzzy', 'hybrid')) -> dict:
    """The four controllers of 5.3 on the same steps (5.3.5): mean metrics of the true force."""
    table = {}
    for kind in kinds:
        runs = [fig65_step(p, kind, a, b, feedforward=False) for a, b in steps]
        table[kind] = {k: float(np.mean([r['truth'][k] for r in runs])) for k in runs[0]['truth']}
        table[kind]['index'] = float(np.mean([performance_index(r['servo_est'] - r['servo_ref']) for r in runs]))
    return table


def unloaded_speed(p: dict, axis: int, voltage: float = 5.0, dt: float | None = None) -> float:
    """Piston speed at full opening with no load (5.3.5: ~300 mm/s vertical)."""
    a = ActuatorParams.from_params(p, axes=(axis,))
    start = a.lo[0] + 0.001
    bench = ActuatorBench(a, Load(x0=start, mass=5.0 if axis == 2 else 50.0), x0=start, force0=0.0,
                          dt=p['sim.physics_period'] if dt is None else dt)
    out = bench.run(lambda t, n, pv: voltage, 0.6)
    span = a.hi[0] - a.lo[0]
    moving = (out['x'] > start + 0.1 * span) & (out['x'] < start + 0.6 * span)
    return float(np.ptp(out['x'][moving]) / (np.sum(moving) * bench.dt)) if moving.any() else 0.0


def _blocked_pressures(a: ActuatorParams, voltage: float) -> tuple[float, float]:
    """Chamber pressures where the valve's net flow into each is zero, the piston held (a blocked
    actuator), for ``voltage`` at the valve amplifier: by bisection on the model's own chamber equations."""
    u = math.copysign(max(abs(voltage) - a.deadzone, 0.0), voltage)
    found = []
    for chamber in (0, 1):
        lo, hi = 0.0, a.supply
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if chamber_rates(a, 0, u, mid, mid, a.supply)[chamber] > 0 else (lo, mid)
        found.append(0.5 * (lo + hi))
    return found[0], found[1]


def blocked_voltage(p: dict, force: float, axis: int = VERTICAL) -> float:
    """The valve voltage at which a blocked actuator settles on ``force`` [N] (p_a A_a - p_b A_b)."""
    a = ActuatorParams.from_params(p, axes=(axis,))
    lo, hi = -a.voltage_limit, a.voltage_limit
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        pa, pb = _blocked_pressures(a, mid)
        lo, hi = (mid, hi) if pa * a.area_a[0] - pb * a.area_b[0] < force else (lo, mid)
    return 0.5 * (lo + hi)


def blocked_port_swing(p: dict, axis: int = VERTICAL) -> float:
    """Voltage span over which a blocked a-port goes from 5 % to 95 % of supply (Fig. 35) [V]."""
    a = ActuatorParams.from_params(p, axes=(axis,))
    volts = np.linspace(-0.5, 0.5, 401)
    frac = np.array([_blocked_pressures(a, volt)[0] / a.supply for volt in volts])
    return float(volts[np.argmax(frac >= 0.95)] - volts[np.argmax(frac >= 0.05)])


#: What ``convergence`` follows: experiment (run at model step dt) -> {figure: its value from the result}.
CONVERGENCE = {
    (lambda p, dt: unloaded_speed(p, VERTICAL, dt=dt)): {'unloaded speed at 5 V [mm/s]': lambda r: 1e3 * r},
    (lambda p, dt: fig44_open_loop(p, dt=dt)): {'Fig. 44 rise time [s]': lambda r: r['tau'],
                                               'Fig. 44 force after the step [N]': lambda r: r['step_to']},
    (lambda p, dt: fig40_lift(p, dt=dt)): {'Figs. 40-42 peak estimate [N]': lambda r: r['peak_estimate'],
                                          'Figs. 40-42 estimate at 5 s [N]': lambda r: r['final_estimate']},
    (lambda p, dt: fig65_step(p, dt=dt)): {'Fig. 65 estimate reach [ms]': lambda r: 1e3 * r['estimate']['reach'],
                                          'Fig. 65 ankle reach [ms]': lambda r: 1e3 * r['truth']['reach'],
                                          'Fig. 65 ankle overshoot [%]': lambda r: 100 * r['truth']['overshoot']},
    (lambda p, dt: leg_in_air(p, dt=dt)): {'Figs. 60-63 top speed in the air [mm/s]': lambda r: 1e3 * r['max_speed'],
                                          'Figs. 60-63 settled force [N]': lambda r: r['final_true']},
    (lambda p, dt: fig67_sequence(p, False, dt=dt)): {'Fig. 67 MAE without feedforward [N]': lambda r: r['mae']},
    (lambda p, dt: fig67_sequence(p, True, dt=dt)): {'Fig. 68 MAE with feedforward [N]': lambda r: r['mae']},
}


def convergence(p: dict, steps=(0.002, 0.001, 0.00025)) -> dict:
    """Each bench figure at each model step: {figure: {step: value}}."""
    table = {}
    for experiment, figures in CONVERGENCE.items():
        results = {dt: experiment(p, dt) for dt in steps}
        for name, figure in figures.items():
            table[name] = {dt: float(figure(r)) for dt, r in results.items()}
    return table

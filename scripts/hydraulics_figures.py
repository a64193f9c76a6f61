#!/usr/bin/env python3
"""Reproduce the actuator figures of thesis Ch. 5 on our model; print the figures, save PNGs.

    python scripts/hydraulics_figures.py [--out out/hydraulics]

Prints, each with the thesis's value next to ours:
  calibration (Fig. 35 pressure gain, 5.3.5 speed, Fig. 44 open-loop rise),
  Figs. 40-42 (lifting the body with 600 N extra), Figs. 45-46 (sinusoidal
  voltage), Fig. 65 (1 000 -> 6 000 N), Figs. 60-63 (force control started in
  the air), Figs. 67-72 (friction feedforward), the four controllers of 5.3 on
  one step set (5.3.5), the
  calibration and validation table (which figure fits a parameter, which is
  held out, and the error of each), and last the convergence table: every bench figure at the thesis's 2 ms step,
  at the bench's (the simulator's physics step, 1 ms) and at a quarter of it.
"""
from __future__ import annotations

import argparse
import pathlib

import matplotlib
import numpy as np

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from mecant_config import params as P  # noqa: E402
from mecant_bringup import experiments as E  # noqa: E402

SEQUENCES = range(20)     # the seeded reference sequences the feedforward is judged on


def fig40(p, out):
    r = E.fig40_lift(p)
    print(f'Figs. 40-42  ref 3347 N (test leg, 3600 N ceiling): estimate {r["estimate_at_2s"]:.0f} N at 2 s, '
          f'{r["final_estimate"]:.0f} N at 5 s, peak {r["peak_estimate"]:.0f} N '
          f'(thesis: exceeds, then returns); piston {1e3 * r["final_position"]:.1f} mm '
          f'(opposing force = reference at {1e3 * r["equilibrium_position"]:.1f} mm + spring); '
          f'cavitation {r["cavitation_time"]:.2f} s, lowest chamber {r["min_pressure"] / 1e5:.2f} bar, '
          f'flow reversals {r["flow_reversals"]}')
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(r['servo_t'], r['servo_est'], label='estimate (Eq. 72)')
    ax[0].plot(r['t'], r['true'], label='true (leg spring)', alpha=0.7)
    ax[0].axhline(r['reference'], ls='--', c='k', label='reference')
    ax[0].set_ylabel('force [N]')
    ax[0].set_title('Fig. 40: one leg lifts the body with 600 N extra')
    ax[1].plot(r['t'], r['u'], label='valve voltage [V]')
    ax[1].plot(r['t'], 100 * r['x'], label='piston [100 mm]')
    ax[1].set_title('Fig. 41: control voltage and piston position')
    ax[2].plot(r['t'], r['pa'] / 1e5, label='a (carrying, smaller area)')
    ax[2].plot(r['t'], r['pb'] / 1e5, label='b (larger area)')
    ax[2].set_ylabel('gauge pressure [bar]')
    ax[2].set_xlabel('time [s]')
    ax[2].set_title('Fig. 42: chamber pressures')
    for a in ax:
        a.legend(loc='best', fontsize=8)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / 'fig40_42_lift.png', dpi=110)
    plt.close(fig)
    return r


def calibration(p, out):
    speed = E.unloaded_speed(p, 1)
    swing = E.blocked_port_swing(p)
    r = E.fig44_open_loop(p)
    print(f'calibration  unloaded vertical speed at 5 V {1e3 * speed:.0f} mm/s (thesis ~300 in the air, 5.4.2); '
          f'blocked port 5-95 % over {1e3 * swing:.0f} mV (thesis 150 mV, 1.2.2, Fig. 35); '
          f'Fig. 44 +30 mV from {r["voltage_from"] * 1e3:.0f} mV ({r["step_from"]:.0f} N supported) rise time constant '
          f'{r["tau"]:.1f} s (thesis ~4 s)')
    fig, ax = plt.subplots(figsize=(8, 4))
    m = r['t'] > 10
    ax.plot(r['t'][m] - 15, r['true'][m])
    ax.set_xlabel('time from the +30 mV step [s]')
    ax.set_ylabel('actuator force [N]')
    ax.set_title(f'Fig. 44: open-loop step after ground contact (tau = {r["tau"]:.1f} s)')
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / 'fig44_open_loop.png', dpi=110)
    plt.close(fig)
    return {'speed': speed, 'swing': swing, 'fig44': r}


def fig45(p):
    """Figs. 45-46 at the thesis's voltages (on three pedestals), then centred inside the valve's swing
    with and without the stick-slip friction: the friction is what puts the ankle behind."""
    rows = {}
    for support in (None, (200.0, 2.3e5), (3000.0, 2.3e5)):
        for freq in (0.5, 2.0):
            r = E.fig45_sine(p, freq, support=support)
            lo, hi = r['estimate_range']
            if support is None:
                rows[freq] = r
            where = 'rigid pedestal' if support is None else f'pedestal {support[0]:.0f} kg on {support[1]:.1e} N/m'
            lag = (f'ankle behind the estimate {r["lag_deg"]:.0f} deg (thesis ~90)'
                   if r['amplitude_estimate'] > 5.0 else 'no swing to compare (thesis: ankle ~90 deg behind)')
            print(f'Figs. 45-46  {freq} Hz, 400 +- 200 mV, {where}: estimate {lo:.0f} .. {hi:.0f} N (amplitude '
                  f'{r["amplitude_estimate"]:.0f} N), ankle amplitude {r["amplitude_true"]:.0f} N, {lag}')
    start = 2000.0
    print(f'Figs. 45-46  centred on the voltage that supports {start:.0f} N (rigid pedestal), estimate / ankle '
          'amplitude [N] and the ankle behind the estimate [deg], with the stick-slip friction | without:')
    for freq in (0.5, 2.0):
        for amplitude in (0.05, 0.1, 0.2):
            r, free = (E.fig45_sine(p, freq, bias=None, amplitude=amplitude, start_force=start, cycles=6,
                                    friction=friction) for friction in (True, False))
            rows[freq, amplitude] = r
            print(f'             {freq} Hz +- {1e3 * amplitude:.0f} mV: {r["amplitude_estimate"]:5.0f} / '
                  f'{r["amplitude_true"]:4.0f} N, {r["lag_deg"]:4.0f} deg | {free["amplitude_estimate"]:5.0f} / '
                  f'{free["amplitude_true"]:4.0f} N, {free["lag_deg"]:4.0f} deg')
    return rows


def fig65(p, out):
    r = E.fig65_step(p)
    e, t = r['estimate'], r['truth']
    free = E.fig65_step(E.without_stick_slip(p))['truth']
    print(f'Fig. 65      1000 -> 6000 N: estimate within 5 % after {1e3 * e["reach"]:.0f} ms (thesis 100), '
          f'true (ankle) after {1e3 * t["reach"]:.0f} ms (thesis 160; {1e3 * r["truth_sampled"]["reach"]:.0f} ms '
          f'sampled as the estimate, {1e3 * free["reach"]:.0f} ms without the stick-slip); '
          f'overshoot estimate {100 * e["overshoot"]:.1f} %, true {100 * t["overshoot"]:.1f} %')
    fig65_candidates(p)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.step(r['servo_t'] - 1.0, r['servo_est'], where='post', label='estimate (leg computer, 40 ms)')
    ax.plot(r['t'] - 1.0, r['true'], label='true (ankle)')
    ax.axhline(6000, ls='--', c='k')
    ax.fill_between([0, 1.5], 5700, 6300, color='g', alpha=0.1, label='5 % band')
    ax.set_xlim(-0.2, 1.0)
    ax.set_xlabel('time from the step [s]')
    ax.set_ylabel('vertical actuator force [N]')
    ax.set_title('Fig. 65: reference 1000 -> 6000 N')
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / 'fig65_step.png', dpi=110)
    plt.close(fig)
    return r


def fig65_candidates(p):
    """Physics that could put the ankle behind the estimate, each measured on Fig. 65's step."""
    vertical = lambda name, value: {name: [p[name][0], value, p[name][2]]}     # noqa: E731
    bar = p['leg.mass'] * p['leg.k_v'] ** 2 / 3.0     # the leg's mass as a uniform bar pivoted at the hip
    tl = P.test_leg(p)
    seal = (p['hydraulics.supply_pressure'] / tl['hydraulics.supply_pressure']
            * (p['hydraulics.area_b'][1] / tl['hydraulics.area_b'][1]) ** 0.5)
    cases = [(f'the leg\'s mass reduced to the piston ({bar:.0f} kg)', dict(p, **vertical('hydraulics.piston_mass', bar)),
              None),
             (f'seal friction x {seal:.1f} (pressure x diameter of the test leg\'s)',
              dict(p, **vertical('hydraulics.stiction_friction', seal * p['hydraulics.stiction_friction'][1]),
                   **vertical('hydraulics.coulomb_friction', seal * p['hydraulics.coulomb_friction'][1])), None),
             ('the body giving under leg 3, the others locked', p, E.body_give(p))]
    for name, q, support in cases:
        r = E.fig65_step(q, support=support)
        reach = lambda k: '  never' if not np.isfinite(r[k]['reach']) else f'{1e3 * r[k]["reach"]:4.0f} ms'  # noqa: E731
        print(f'             {name}: estimate {reach("estimate")}, ankle {reach("truth")} '
              f'({reach("truth_sampled")} sampled alike); overshoot {100 * r["estimate"]["overshoot"]:.0f} / '
              f'{100 * r["truth"]["overshoot"]:.0f} %')


def in_air(p, out):
    r = E.leg_in_air(p)
    print(f'Figs. 60-63  started in the air: contact after {r["contact_time"]:.2f} s at up to '
          f'{1e3 * r["max_speed"]:.0f} mm/s, integral clamped at {p["leg_control.pi_integral_limit"]} V, '
          f'final true force {r["final_true"]:.0f} N (ref 3300)')
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(r['servo_t'], r['servo_est'], label='estimate')
    ax[0].plot(r['t'], r['true'], label='true')
    ax[0].axhline(3300, ls='--', c='k')
    ax[0].set_ylabel('force [N]')
    ax[0].legend()
    ax[1].plot(r['t'], 1e3 * r['x'], label='piston [mm]')
    ax[1].plot(r['t'], 1e3 * r['v'], label='speed [mm/s]')
    ax[1].plot(r['t'], 100 * r['u'], label='voltage [10 mV]')
    ax[1].set_xlabel('time [s]')
    ax[1].legend()
    ax[0].set_title('Figs. 60-63: force control started with the foot in the air')
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / 'fig60_63_in_air.png', dpi=110)
    plt.close(fig)
    return r


def fig67(p, out):
    off, on = E.fig67_sequence(p, False), E.fig67_sequence(p, True)
    thesis = E.fig67_sequence(dict(p, **E.THESIS_TABLE3), True)
    cut = 100 * (1 - on['mae'] / off['mae'])
    print(f'Figs. 67-68  mean |true - ref|: {off["mae"]:.1f} N without, {on["mae"]:.1f} N with feedforward '
          f'({cut:.0f} % less; thesis 237.7 -> 189.1, 20 %); with the thesis\'s own Table 3 values '
          f'{thesis["mae"]:.1f} N (tables differ: see docs/HYDRAULICS.md)')
    cuts = E.feedforward_over_sequences(p, SEQUENCES, {'ours (identified on single steps)': {},
                                                       'the thesis\'s Table 3': E.THESIS_TABLE3})
    print(f'             over {len(SEQUENCES)} seeded sequences (not those the table was identified on), '
          f'the error cut by the feedforward:')
    for name, c in cuts.items():
        print(f'             {name:36s} mean {100 * c.mean():5.1f} %, std {100 * c.std():4.1f} %, '
              f'range {100 * c.min():5.1f} .. {100 * c.max():5.1f} %')
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for a, r, name in ((ax[0], off, 'Fig. 67: without'), (ax[1], on, 'Fig. 68: with')):
        a.plot(r['t'], r['ref'], 'k--', label='reference')
        a.plot(r['t'], r['true'], label='true force')
        a.set_title(f'{name} friction feedforward (MAE {r["mae"]:.0f} N)')
        a.set_ylabel('force [N]')
        a.grid(alpha=0.3)
    ax[1].step(on['servo_t'], on['servo_comp'], where='post', alpha=0.6, label='compensated ref (Fig. 69)')
    ax[1].legend(fontsize=8)
    ax[1].set_xlabel('time [s]')
    fig.tight_layout()
    fig.savefig(out / 'fig67_68_feedforward.png', dpi=110)
    plt.close(fig)
    figs = {}
    for name, seq in (('Fig. 70 (1900 / 700 N)', E.FIG70_SEQUENCE), ('Figs. 71-72 (small forces)', E.FIG71_SEQUENCE)):
        without, with_ = (E.fig67_sequence(p, ff, sequence=seq)['mae'] for ff in (False, True))
        figs[name] = 1 - with_ / without
        print(f'             {name}: {without:.1f} N without, {with_:.1f} N with feedforward '
              f'({100 * figs[name]:.0f} % less; thesis: "greatly improved")')
    return {'cut': 1 - on['mae'] / off['mae'], 'off': off['mae'], 'on': on['mae'],
            'cuts': cuts['ours (identified on single steps)'], 'figs': figs}


def controllers(p):
    table = E.compare_controllers(p)
    print('5.3.5        controllers on steps 1000->3000, 3000->1000, 2000->6000 N (true force, mean):')
    print(f'             {"":12s}{"reach [ms]":>12s}{"overshoot":>10s}{"RMS [N]":>9s}{"osc. [N]":>9s}'
          f'{"Eq. 73":>10s}')
    for kind, m in table.items():
        print(f'             {kind:12s}{1e3 * m["reach"]:12.0f}{100 * m["overshoot"]:9.1f}%'
              f'{m["rms"]:9.0f}{m["oscillation"]:9.0f}{m["index"]:10.3g}')


def validation(cal, f40, f45, f65, air, f67):
    """The calibration and validation table (docs/HYDRAULICS.md): figure, thesis, ours, error, role."""
    cuts = f67['cuts']
    rows = [
        ('5.4.2: vertical speed in the air [mm/s]', 300.0, 1e3 * cal['speed'], 'fitted: valve_gain'),
        ('1.2.2 / Fig. 35: blocked port swing 0 -> supply [mV]', 150.0, 1e3 * cal['swing'],
         'fitted: valve_underlap'),
        ('Fig. 65: estimate reach [ms]', 100.0, 1e3 * f65['estimate']['reach'],
         "fitted: pi_p_gain, MECANT I's hose_compliance"),
        ('Fig. 44 (test leg): open-loop rise [s]', 4.0, cal['fig44']['tau'], "fitted: the test leg's hose_compliance"),
        ('Figs. 40-42 (test leg): estimate at 2 s [N]', 3347.0, f40['estimate_at_2s'], 'held out'),
        ('  the same at 5 s [N]', 3347.0, f40['final_estimate'], 'held out'),
        ('Fig. 42 (test leg): cavitation plateau [s]', 0.45, f40['cavitation_time'], 'held out'),
        ('Figs. 45-46 (test leg): ankle behind the estimate, 2 Hz [deg]', 90.0, f45[2.0]['lag_deg'], 'held out'),
        ('  the same, +- 200 mV inside the swing, 0.5 Hz [deg]', 90.0, f45[0.5, 0.2]['lag_deg'], 'held out'),
        ('  the same, +- 200 mV inside the swing, 2 Hz [deg]', 90.0, f45[2.0, 0.2]['lag_deg'], 'held out'),
        ('Fig. 65: ankle reach, sampled as the estimate [ms]', 160.0, 1e3 * f65['truth_sampled']['reach'],
         'held out'),
        ('Figs. 60-61 (test leg): top speed in the air [mm/s]', 300.0, 1e3 * air['max_speed'], 'held out'),
        ('Fig. 67 (test leg): error without feedforward [N]', 237.7, f67['off'], 'held out'),
        ('Fig. 68 (test leg): error with feedforward [N]', 189.1, f67['on'], 'held out'),
        ('Figs. 67-68: feedforward error cut [%]', 20.0, 100 * f67['cut'], 'held out'),
        (f'  the same, mean over {len(cuts)} seeded sequences [%]', 20.0, 100 * cuts.mean(), 'held out'),
        *((f'{name}: feedforward error cut [%]', 20.0, 100 * cut, 'held out (thesis: "greatly improved")')
          for name, cut in f67['figs'].items()),
    ]
    print('validation   figure, thesis, ours, error, role (docs/HYDRAULICS.md "Calibration and validation"):')
    for name, thesis, ours, role in rows:
        print(f'             {name:52s}{thesis:9.4g}{ours:9.4g}{100 * (ours - thesis) / thesis:+8.0f} %   {role}')


def convergence(p):
    table = E.convergence(p)
    steps = list(next(iter(table.values())))
    bench = p['sim.physics_period']
    quarter = min(steps)
    print(f'convergence  the bench figures at each model step (bench: {1e3 * bench:g} ms; '
          f'change: {1e3 * bench:g} ms against {1e3 * quarter:g} ms, of the value or of the step):')
    print(f'             {"figure":42s}' + ''.join(f'{f"{1e3 * dt:g} ms":>10s}' for dt in steps) + f'{"change":>9s}')
    worst = 0.0
    for name, row in table.items():   # a figure in % of a step (an overshoot) changes by points of that step
        change = abs(row[bench] - row[quarter]) / (100.0 if name.endswith('[%]') else abs(row[quarter]))
        worst = max(worst, change)
        print(f'             {name:42s}' + ''.join(f'{v:10.4g}' for v in row.values()) + f'{100 * change:8.1f}%')
    print(f'             largest change {100 * worst:.1f} % (goal <= 3 %)')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', type=pathlib.Path, default=pathlib.Path('out/hydraulics'))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    p = P.load()
    cal, f40, f45 = calibration(p, args.out), fig40(p, args.out), fig45(p)
    f65, air, f67 = fig65(p, args.out), in_air(p, args.out), fig67(p, args.out)
    controllers(p)
    square = E.fig53_square(p)
    print('Fig. 53      square wave 2000 / 1000 N, ankle less estimate (thesis: the ankle exceeds it): '
          + ', '.join(f'{level:.0f} N: {r["ankle_minus_estimate"]:+.0f} N' for level, r in square.items()))
    validation(cal, f40, f45, f65, air, f67)
    convergence(p)
    print(f'plots in {args.out}/')


if __name__ == '__main__':
    main()

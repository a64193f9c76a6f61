#!/usr/bin/env python3
"""Walk each scenario under the three control schemes and compare them (thesis 6.2).

    python scripts/compare_schemes.py [--runs walk_flat,walk_soft,...] [--schemes support,decomposed,position]
                                      [--duration S] [--seeds 0,1,2,3] [--out out/compare]

For every run and scheme (``body_control.leg_mode``: ``support`` = full force
control, ``decomposed`` = vertical force / horizontal position (6.2),
``position`` = the position-controlled baseline) it plays the same seeded run
on the in-process graph, records a bag and computes the walking figures of
:func:`mecant_bringup.analysis.walk_figures` from it. Writes ``table.md``
(Markdown, one row per run and scheme, and the walk_soft ratios against the
baseline) and PNGs: attitude traces, gait diagram, foot trajectories and the
force distribution over a stride. With several ``--seeds`` the table and the
plots are the first seed's, and a second table gives figures' range and
median over the seeds. For many seeds, terrains and parameter sets, without
bags and plots, use a campaign (``scripts/campaign.py campaigns/schemes.yaml``).
"""
from __future__ import annotations

import argparse
import pathlib
import shutil
import sys

import numpy as np

from mecant_bringup import analysis as A
from mecant_bringup.graph import record_run
from mecant_bringup.runs import load_run

SCHEMES = ('support', 'decomposed', 'position')
RUNS = ('walk_flat', 'walk_uneven', 'walk_soft', 'walk_hole', 'walk_turn')
COLUMNS = [('rms_roll', 'RMS roll [deg]', '{:.2f}'), ('rms_pitch', 'RMS pitch [deg]', '{:.2f}'),
           ('max_attitude', 'max att. [deg]', '{:.1f}'), ('altitude_error', 'alt. RMS [mm]', '{:.0f}'),
           ('interaction_force', 'interaction [N]', '{:.0f}'), ('energy', 'energy [kJ]', '{:.1f}'),
           ('max_slip_ratio', 'max Ft/Fn', '{:.2f}'), ('touchdown_slip_ratio', 'touch-down Ft/Fn', '{:.2f}'),
           ('belly_contacts', 'belly', '{:.0f}'),
           ('speed', 'speed [m/s]', '{:.3f}')]
SCALE = {'altitude_error': 1e3, 'energy': 1e-3}


def table(results: dict) -> str:
    lines = ['| run | scheme | ' + ' | '.join(c[1] for c in COLUMNS) + ' |',
             '| --- | --- | ' + ' | '.join('---:' for _ in COLUMNS) + ' |']
    for (run, scheme), f in results.items():
        cells = [fmt.format(f.get(k, float('nan')) * SCALE.get(k, 1.0)) for k, _, fmt in COLUMNS]
        lines.append(f'| {run} | {scheme} | ' + ' | '.join(cells) + ' |')
    for run in sorted({r for r, _ in results}):
        base = results.get((run, 'position'))
        if base is None:
            continue
        for scheme in ('support', 'decomposed'):
            f = results.get((run, scheme))
            if f is None:
                continue
            ratios = ', '.join(f'{k} {f[k] / base[k]:.2f}' for k in ('rms_roll', 'rms_pitch', 'energy',
                                                                      'interaction_force') if base.get(k))
            lines.append(f'\n{run}, {scheme} / position: {ratios}')
    return '\n'.join(lines) + '\n'


SPREAD = ('max_slip_ratio', 'max_attitude', 'rms_pitch', 'speed')


def spread_table(runs: dict, seeds: list[int]) -> str:
    """Markdown: per run and scheme, min-max (median) of the ``SPREAD`` figures over ``seeds``."""
    cols = [c for c in COLUMNS if c[0] in SPREAD]
    lines = [f'\nOver seeds {", ".join(map(str, seeds))}: min-max (median)\n',
             '| run | scheme | ' + ' | '.join(c[1] for c in cols) + ' |',
             '| --- | --- | ' + ' | '.join('---:' for _ in cols) + ' |']
    for (run, scheme), figures in runs.items():
        cells = []
        for k, _, fmt in cols:
            v = np.array([f.get(k, np.nan) for f in figures]) * SCALE.get(k, 1.0)
            cells.append(f'{fmt.format(np.min(v))}-{fmt.format(np.max(v))} ({fmt.format(np.median(v))})')
        lines.append(f'| {run} | {scheme} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def plots(series: dict, out: pathlib.Path) -> list[pathlib.Path]:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    files = []
    for run in sorted({r for r, _ in series}):
        items = [(sc, s) for (r, sc), s in series.items() if r == run]
        fig, ax = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
        for sc, s in items:
            ax[0].plot(s.t, np.degrees(s.roll), label=sc)
            ax[1].plot(s.t, np.degrees(s.pitch), label=sc)
        ax[0].set_ylabel('roll [deg]')
        ax[1].set_ylabel('pitch [deg]')
        ax[1].set_xlabel('time [s]')
        ax[0].legend()
        ax[0].set_title(f'{run}: attitude by control scheme (truth)')
        files.append(_save(fig, out / f'{run}_attitude.png'))
        fig, axes = plt.subplots(len(items), 1, figsize=(9, 1.6 * len(items) + 1), sharex=True, squeeze=False)
        for a, (sc, s) in zip(axes[:, 0], items):
            for leg in range(1, 7):
                on = np.array([leg in sup for sup in s.support])
                a.fill_between(s.body_t, leg - 0.4, leg + 0.4, where=on, step='post', color='k', linewidth=0)
            a.set_yticks(range(1, 7))
            a.set_ylabel(f'{sc}\nleg')
        axes[0, 0].set_title(f'{run}: gait diagram (black = supporting)')
        axes[-1, 0].set_xlabel('time [s]')
        files.append(_save(fig, out / f'{run}_gait.png'))
        fig, ax = plt.subplots(1, len(items), figsize=(4 * len(items), 3.5), squeeze=False)
        for a, (sc, s) in zip(ax[0], items):
            for leg in (1, 3, 5):
                if leg in s.leg_foot:
                    a.plot(s.leg_foot[leg][:, 0], s.leg_foot[leg][:, 2], lw=0.8, label=f'leg {leg}')
            a.set_title(f'{sc}: feet, body frame')
            a.set_xlabel('x [m]')
            a.set_ylabel('z [m]')
        ax[0][0].legend(fontsize=7)
        files.append(_save(fig, out / f'{run}_feet.png'))
        fig, ax = plt.subplots(1, len(items), figsize=(4 * len(items), 3.5), squeeze=False, sharey=True)
        for a, (sc, s) in zip(ax[0], items):
            for leg in range(1, 7):
                if leg in s.cmd_t:
                    k = (s.cmd_t[leg] > 10.0) & (s.cmd_t[leg] < 16.0)
                    a.plot(s.cmd_t[leg][k], s.cmd[leg][k, 2], lw=0.8, label=f'leg {leg}')
            a.set_title(f'{sc}: F_z orders over a stride')
            a.set_xlabel('time [s]')
        ax[0][0].set_ylabel('F_z order [N]')
        ax[0][0].legend(fontsize=7)
        files.append(_save(fig, out / f'{run}_distribution.png'))
    return files


def _save(fig, path: pathlib.Path) -> pathlib.Path:
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--runs', default=','.join(RUNS))
    ap.add_argument('--schemes', default=','.join(SCHEMES))
    ap.add_argument('--duration', type=float, help='simulated seconds per run (default: the run file\'s)')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--seeds', help='comma-separated seeds (default: --seed); the table and plots are the first\'s')
    ap.add_argument('--out', type=pathlib.Path, default=pathlib.Path('out/compare'))
    args = ap.parse_args()
    try:
        seeds = [int(x) for x in args.seeds.split(',')] if args.seeds else [args.seed]
    except ValueError:
        print(f'compare_schemes: --seeds {args.seeds!r}: not a comma-separated list of integers', file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    results, series, over_seeds = {}, {}, {}
    for name in args.runs.split(','):
        run = load_run(name)
        for scheme in args.schemes.split(','):
            if scheme not in SCHEMES:
                print(f'compare_schemes: unknown scheme {scheme!r} ({", ".join(SCHEMES)})', file=sys.stderr)
                return 2
            for seed in seeds:
                bag = args.out / (f'{name}_{scheme}' if seed == seeds[0] else f'{name}_{scheme}_seed{seed}')
                if bag.exists():
                    shutil.rmtree(bag)
                wall, _, _ = record_run(run, bag, args.duration, seed=seed, overrides={'body_control.leg_mode': scheme})
                s = A.read_bag(bag)
                f = A.walk_figures(s, run.settle)
                over_seeds.setdefault((name, scheme), []).append(f)
                if seed == seeds[0]:
                    results[(name, scheme)], series[(name, scheme)] = f, s
                print(f'{name:12s} {scheme:10s} seed {seed}: RMS roll {f["rms_roll"]:.2f} pitch {f["rms_pitch"]:.2f} '
                      f'deg, energy {f["energy"] / 1e3:.1f} kJ, interaction {f.get("interaction_force", 0):.0f} N, '
                      f'max Ft/Fn {f.get("max_slip_ratio", float("nan")):.2f}, belly {f["belly_contacts"]:.0f}, '
                      f'speed {f["speed"]:.3f} m/s ({wall:.0f} s wall)', flush=True)
    text = table(results) + (spread_table(over_seeds, seeds) if len(seeds) > 1 else '')
    (args.out / 'table.md').write_text(text)
    print(text)
    files = plots(series, args.out)
    print('plots: ' + ', '.join(str(f) for f in files))
    return 0


if __name__ == '__main__':
    sys.exit(main())

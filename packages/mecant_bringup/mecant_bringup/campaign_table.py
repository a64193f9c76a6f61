"""The table and plots of a campaign (:mod:`mecant_bringup.campaign`) from its rows.

``cases.csv`` (one line per case), ``summary.csv`` and ``summary.md`` (per run,
variant and parameter set and per metric: cases, median, 5-95 %, pass rate,
then the walking figures as one wide table) and ``plots/METRIC.png``. Pure
Python with numpy and matplotlib; no rclpy.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np

from .campaign import Campaign, expand, read_rows

__all__ = ['table_rows', 'summary', 'wide_table', 'write_table']

IDENTITY = ('run', 'seed', 'variant', 'parameters')      # what names a case in the tables


def _values(row: dict) -> dict[str, float]:
    v = {f'{k}': m['value'] for k, m in (row.get('metrics') or {}).items()}
    v.update(row.get('figures') or {})
    return v


def _groups(c: Campaign, rows: dict[str, dict]) -> dict[tuple, list[dict]]:
    """The finished rows by (run, variant, parameter set), in grid order."""
    groups: dict[tuple, list[dict]] = {}
    for case in expand(c):
        if case.key in rows:
            groups.setdefault((case.run, case.variant, case.parameters), []).append(rows[case.key])
    return groups


def table_rows(c: Campaign, rows: dict[str, dict]) -> list[dict]:
    """One flat row per case of ``c`` found in ``rows``, in grid order (wall time left out: not a result)."""
    out = []
    for case in expand(c):
        r = rows.get(case.key)
        if r is None:
            continue
        flat = {k: r[k] for k in IDENTITY}
        flat.update(digest=r.get('digest', ''), version=r['version'], error=r['error'] or '')
        flat.update(_values(r))
        flat.update({f'{k}.ok': m['ok'] for k, m in (r.get('metrics') or {}).items()})
        out.append(flat)
    return out


def summary(c: Campaign, rows: dict[str, dict]) -> list[dict]:
    """Per run, variant and parameter set, per metric: cases, median, 5-95 % range, pass rate."""
    groups = _groups(c, rows)
    out = []
    for (run, variant, pset), rs in groups.items():
        failed = sum(1 for r in rs if r['error'])
        names = sorted({k for r in rs for k in _values(r)})
        for name in names:
            vals = np.array([_values(r)[name] for r in rs if name in _values(r)], float)
            oks = [r['metrics'][name]['ok'] for r in rs if name in (r.get('metrics') or {})]
            finite = vals[np.isfinite(vals)]
            q = np.percentile(finite, [5, 50, 95]) if len(finite) else [math.nan] * 3
            out.append({'run': run, 'variant': variant, 'parameters': pset, 'metric': name, 'cases': len(vals),
                        'failed_cases': failed, 'median': float(q[1]), 'p5': float(q[0]), 'p95': float(q[2]),
                        'pass_rate': (sum(oks) / len(oks)) if oks else math.nan})
    return out


def _fmt(v) -> str:
    if isinstance(v, float):
        return 'nan' if math.isnan(v) else f'{v:.4g}'
    return str(v)


def write_table(c: Campaign, out: pathlib.Path) -> list[pathlib.Path]:
    """``cases.csv`` (every case), ``summary.csv`` and ``summary.md`` (medians, ranges, pass rates) and
    a PNG per metric (its distribution by parameter set, one panel per run)."""
    import csv
    rows = read_rows(out / 'cases.jsonl')
    cases, summ = table_rows(c, rows), summary(c, rows)
    files = []
    for name, data in (('cases.csv', cases), ('summary.csv', summ)):
        cols = list(dict.fromkeys(k for r in data for k in r))
        with (out / name).open('w', newline='') as f:
            w = csv.DictWriter(f, fieldnames=cols)
            w.writeheader()
            w.writerows([{k: _fmt(r.get(k, '')) for k in cols} for r in data])
        files.append(out / name)
    total = len(expand(c))
    lines = [f'# Campaign {c.name}', '',
             f'{len(cases)} of {total} cases, {sum(1 for r in cases if r["error"])} failed to run; '
             f'code {", ".join(sorted({r["version"] for r in cases})) or "-"}. '
             'Median and 5-95 % range over the seeds; pass rate of the run file\'s metrics.', '',
             '| run | variant | parameters | metric | cases | median | 5-95 % | pass |',
             '| --- | --- | --- | --- | ---: | ---: | ---: | ---: |']
    for r in summ:
        rate = '' if math.isnan(r['pass_rate']) else f'{100 * r["pass_rate"]:.0f} %'
        lines.append(f'| {r["run"]} | {r["variant"]} | {r["parameters"]} | {r["metric"]} | {r["cases"]} | '
                     f'{_fmt(r["median"])} | {_fmt(r["p5"])} - {_fmt(r["p95"])} | {rate} |')
    (out / 'summary.md').write_text('\n'.join(lines) + '\n' + wide_table(c, rows))
    files.append(out / 'summary.md')
    return files + _plots(c, rows, out)


WIDE = (('rms_roll', 'RMS roll [deg]', 1.0, '{:.2f}'), ('rms_pitch', 'RMS pitch [deg]', 1.0, '{:.2f}'),
        ('max_attitude', 'max att. [deg]', 1.0, '{:.1f}'), ('altitude_error', 'alt. RMS [mm]', 1e3, '{:.0f}'),
        ('interaction_force', 'interaction [N]', 1.0, '{:.0f}'), ('energy', 'energy [kJ]', 1e-3, '{:.1f}'),
        ('max_slip_ratio', 'max Ft/Fn', 1.0, '{:.2f}'), ('belly_contacts', 'belly', 1.0, '{:.0f}'),
        ('speed', 'speed [m/s]', 1.0, '{:.3f}'))


def wide_table(c: Campaign, rows: dict[str, dict]) -> str:
    """Markdown, one row per run, variant and parameter set: the walking figures' medians with their
    5-95 % range, and the share of cases that passed every metric of their run file."""
    groups = _groups(c, rows)
    cols = [w for w in WIDE if any(w[0] in (r.get('figures') or {}) for rs in groups.values() for r in rs)]
    if not cols:
        return ''
    lines = ['', 'Walking figures: median (5-95 %) over the cases; "passed": cases that met every metric of '
             'their run file.', '',
             '| run | variant | parameters | cases | ' + ' | '.join(w[1] for w in cols) + ' | passed |',
             '| --- | --- | --- | ---: | ' + ' | '.join('---:' for _ in cols) + ' | ---: |']
    for (run, variant, pset), rs in groups.items():
        cells = []
        for key, _, scale, fmt in cols:
            v = np.array([(r.get('figures') or {}).get(key, math.nan) for r in rs], float) * scale
            v = v[np.isfinite(v)]
            lo, med, hi = np.percentile(v, [5, 50, 95]) if len(v) else (math.nan,) * 3
            cells.append(f'{fmt.format(med)} ({fmt.format(lo)}-{fmt.format(hi)})' if len(v) > 1 else fmt.format(med))
        passed = sum(1 for r in rs if not r['error'] and all(m['ok'] for m in r['metrics'].values()))
        lines.append(f'| {run} | {variant} | {pset} | {len(rs)} | ' + ' | '.join(cells) + f' | {passed}/{len(rs)} |')
    return '\n'.join(lines) + '\n'


def _plots(c: Campaign, rows: dict, out: pathlib.Path) -> list[pathlib.Path]:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    names = sorted({k for r in rows.values() for k in _values(r)})
    psets = [n for n, _ in c.parameters]
    files = []
    (out / 'plots').mkdir(exist_ok=True)
    for name in names:
        fig, axes = plt.subplots(1, len(c.runs), figsize=(3.2 * len(c.runs) + 1, 3.4), squeeze=False, sharey=True)
        for ax, run in zip(axes[0], c.runs):
            data = [[_values(rows[k.key]).get(name, math.nan) for k in expand(c)
                     if k.key in rows and k.run == run and k.parameters == ps] for ps in psets]
            data = [[v for v in d if np.isfinite(v)] for d in data]
            ax.boxplot([d or [math.nan] for d in data], showfliers=True)
            ax.set_xticks(range(1, len(psets) + 1), psets, rotation=30, fontsize=8)
            for x, d in enumerate(data, start=1):
                ax.plot(np.full(len(d), x) + np.linspace(-0.12, 0.12, len(d)), d, '.', ms=3, alpha=0.6)
            ax.set_title(run, fontsize=9)
        axes[0, 0].set_ylabel(name)
        fig.suptitle(f'{c.name}: {name} by parameter set (every seed and variant)', fontsize=10)
        fig.tight_layout()
        path = out / 'plots' / f'{name}.png'
        fig.savefig(path, dpi=90)
        plt.close(fig)
        files.append(path)
    return files

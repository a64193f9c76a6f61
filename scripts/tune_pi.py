#!/usr/bin/env python3
"""Find the PI I-gain table (Fig. 52) and the static friction table (Table 3) on the actuator model.

The thesis tuned the I-gain table by hand and by the performance index of
Eq. 73 (5.3.2) on its test leg (Fig. 52) and again on MECANT I's legs, and
identified Table 3 on the test leg (5.4.1). This script does the same
automatically on the bench of ``mecant_sim.bench`` (vertical actuator, leg
locked to its pedestal: the hardest case, 5.3.1):

1. for MECANT I's actuator and for the test leg's, for every breakpoint F of
   ``pi_table_force`` it runs two steps onto F (from above and from below)
   for each I-gain of a log grid and keeps the gain with the smallest Eq. 73
   index ``sum e^2 + k |delta e|``;
2. on the test leg, for every cell of Table 3 (class of the new |reference|
   x small/large change x decrease/increase) it runs a representative step
   with each compensation of a grid and keeps the one with the smallest mean
   absolute error of the true (ankle) force. The thesis's own Table 3 is
   printed next to ours.

It then writes ``leg_control.pi_table_gain``, ``test_leg.pi_table_gain``,
``ff_small_change`` and ``ff_large_change`` into the parameter YAML
(``--dry-run`` only prints). Takes a few minutes.

    python scripts/tune_pi.py [--dry-run] [--params FILE]
"""
from __future__ import annotations

import argparse
import pathlib
import re
import sys
import time

import numpy as np

from mecant_config import params as P
from mecant_leg_ctrl.force_control import performance_index
from mecant_bringup import experiments as E

GAINS = np.geomspace(3e-5, 3e-3, 25)           # [V/(N s)] I-gain grid
COMPENSATIONS = np.arange(-600.0, 601.0, 25.0)  # [N] Table 3 grid
THESIS_SMALL = [-190, 250, -120, 220, 25, 400, 100, 450]
THESIS_LARGE = [-80, -570, 420, -540, 370, 25, 375, 550]


def strongest(p: dict) -> float:
    """The largest force the vertical actuator pushes [N]: its carrying area at the supply pressure."""
    return p['hydraulics.area_a'][1] * p['hydraulics.supply_pressure']


def tune_gain(p: dict, force: float, k: float = 0.01) -> tuple[float, float]:
    """Best I-gain at one table breakpoint: minimum Eq. 73 index over two steps onto ``force``."""
    d = max(0.3 * force, 500.0)
    above = min(force + d, 0.5 * (force + strongest(p)))
    best = (np.inf, GAINS[0])
    for gain in GAINS:
        q = dict(p)
        q['leg_control.pi_table_gain'] = [float(gain)] * len(p['leg_control.pi_table_force'])
        index = 0.0
        for start in (above, force - d):   # from above, but from a force the actuator can push
            r = E.fig65_step(q, 'pi', start, force, t_step=0.4, duration=2.4, feedforward=False)
            after = r['servo_t'] >= 0.4
            index += performance_index(r['servo_est'][after] - r['servo_ref'][after], k)
        best = min(best, (index, float(gain)))
    return best[1], best[0]


def tune_table3(p: dict) -> tuple[list[float], list[float]]:
    """Identify the Table 3 compensations on the test leg's model: one representative step per cell."""
    classes = p['leg_control.ff_force_classes']
    limit = p['leg_control.ff_change_limit']
    lows = [0.0, *classes[:-1]]
    small, large = [], []
    for row, (lo, hi) in enumerate(zip(lows, classes)):
        target = 0.5 * (lo + hi)
        for table, change in ((small, 0.6 * limit), (large, 2.5 * limit)):
            for sign in (+1, -1):        # decrease of |F| first (the thesis's order), then increase
                start = max(target + sign * change, 0.0)
                best = (np.inf, 0.0)
                for c in COMPENSATIONS:
                    q = dict(p)
                    cell = [0.0] * 8
                    cell[2 * row + (0 if sign > 0 else 1)] = float(c)
                    q['leg_control.ff_small_change'] = cell if table is small else [0.0] * 8
                    q['leg_control.ff_large_change'] = cell if table is large else [0.0] * 8
                    r = E.fig67_sequence(q, True, sequence=((0.0, start), (0.5, target)), duration=2.5)
                    best = min(best, (r['mae'], float(c)))
                table.append(best[1])
    return small, large


def write_yaml(path: pathlib.Path, values: dict[str, list[float]]):
    """Replace the values of dotted names (``section.key``) in the YAML, keeping its comments."""
    text = path.read_text()
    for name, vals in values.items():
        section, key = name.split('.')
        start = re.search(rf'\n([ ]*){section}:\n', text)
        if start is None:
            sys.exit(f'{section}: no such section in {path}')
        end = re.compile(rf'\n{start.group(1)}\S').search(text, start.end())
        end = end.start() if end else len(text)
        pattern = rf'(\n\s*{key}: )\[[^\]]*\]' if isinstance(vals, list) else rf'(\n\s*{key}: )\S+'
        body, n = re.subn(pattern, lambda m: m.group(1) + _sci(vals, key), text[start.end() - 1:end])
        if n != 1:
            sys.exit(f'{name}: not found exactly once in {path}')
        text = text[:start.end() - 1] + body + text[end:]
    path.write_text(text)


def _sci(vals, key):
    if not isinstance(vals, list):
        return f'{vals:.2e}'.replace('e-0', 'e-')
    if key == 'pi_table_gain':  # PyYAML needs a dot and a signed exponent: 1.0e-4
        return '[' + ', '.join(f'{v:.2e}'.replace('e-0', 'e-') for v in vals) + ']'
    return '[' + ', '.join(f'{v:.1f}' for v in vals) + ']'


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dry-run', action='store_true', help='print, do not write the YAML')
    ap.add_argument('--params', type=pathlib.Path, default=P.default_path())
    ap.add_argument('--p-gain', type=float, help='constant P gain [V/N] to tune the table for (and write)')
    args = ap.parse_args()
    p = P.load(args.params)
    if args.p_gain is not None:
        p['leg_control.pi_p_gain'] = args.p_gain
    t0 = time.perf_counter()
    tables = {}
    for name, actuator in (('leg_control.pi_table_gain', "MECANT I's"), ('test_leg.pi_table_gain', "the test leg's")):
        q = P.test_leg(p) if name.startswith('test_leg') else p
        print(f'I-gain table of {actuator} vertical actuator (Eq. 73, k = 0.01):')
        tables[name] = []
        for force in p['leg_control.pi_table_force']:
            if force > 0.9 * strongest(q):     # beyond what the actuator can push: keep the last gain
                tables[name].append(tables[name][-1])
                print(f'  |F| = {force:8.0f} N   beyond the actuator ({strongest(q):.0f} N): I as the row above')
                continue
            gain, index = tune_gain(q, force)
            tables[name].append(gain)
            print(f'  |F| = {force:8.0f} N   I = {gain:.2e} V/(N s)   index = {index:.3g}')
        p[name] = tables[name]
    small, large = tune_table3(p)
    print('Table 3 (compensation for decrease / increase of |F|) [N], ours vs thesis:')
    names = ('x small', 'small', 'medium', 'large')
    for row, name in enumerate(names):
        s, lg, ts, tl = (v[2 * row:2 * row + 2] for v in (small, large, THESIS_SMALL, THESIS_LARGE))
        print(f'  {name:8s} change < limit {s[0]:6.0f} / {s[1]:6.0f}   (thesis {ts[0]:5.0f} / {ts[1]:5.0f})'
              f'   change > limit {lg[0]:6.0f} / {lg[1]:6.0f}   (thesis {tl[0]:5.0f} / {tl[1]:5.0f})')
    print(f'tuned in {time.perf_counter() - t0:.0f} s')
    if not args.dry_run:
        values = dict(tables, **{'leg_control.ff_small_change': small, 'leg_control.ff_large_change': large})
        if args.p_gain is not None:
            values['leg_control.pi_p_gain'] = args.p_gain
        write_yaml(args.params, values)
        P.load(args.params)  # still valid
        print(f'wrote {args.params}')


if __name__ == '__main__':
    main()

#!/usr/bin/env python3
"""Thesis 4.3 distribution cases as side and top views (Figs. 21-24, 27-32) and Table 2.

For each case: one panel pair (side view X-Z, top view X-Y) per method or
plane, the max tangential/normal ratio (in the terrain frame) and the sum of
|F|. Then what the thesis says of its figures against ours (``claims``), and
the floating-point operation counts of our two-phase implementation for
N = 3..6, counted by instrumentation (a float type that counts every
arithmetic operation it takes part in), against the thesis's Table 2.

Legs are numbered as in the thesis: odd on the left (+y), even on the right,
front to rear (List 1's feet are legs 1, 4, 5). The four-leg worst case of
Figs. 23 and 27-29 is legs 1, 4, 5, 6, each at the outermost corner of its
constrained walking volume (CWV, half sizes est. 0.25 m in x, 0.2 m in y;
the middle leg 4 at its rear corner, the worse one under the backward
acceleration), so that legs 5 and 6 stand at the same x ("seem to be in the
same position in the side view").

    python scripts/distribution_figures.py [--out DIR]
"""
import argparse
import math
import pathlib

import numpy as np

from mecant_body_ctrl import distribution as D
from mecant_body_ctrl.errors import InfeasibleDistribution

W = 12000.0
HALF_CWV = (0.25, 0.2)                    # [m] CWV half sizes in x and y (est.)
SIX = np.array([[x, y, -0.61] for x in (0.715, 0.0, -0.715) for y in (1.2115, -1.2115)])   # legs 1..6
LIST1 = SIX[[0, 3, 4]]                    # legs 1, 4, 5


def feet(legs, dx=(), dy=()):
    """Foot positions of ``legs`` (1..6): the CWV centres moved by ``dx``, ``dy`` in units of its half sizes."""
    at = SIX[np.asarray(legs) - 1].copy()
    at[:, 0] += HALF_CWV[0] * np.asarray(dx or [0.0] * len(legs), float)
    at[:, 1] += HALF_CWV[1] * np.asarray(dy or [0.0] * len(legs), float)
    return at


CORNERS4 = feet([1, 4, 5, 6], dx=[1, -1, -1, -1], dy=[1, -1, 1, -1])   # the outermost corners
# Figs. 30-31: two successive instants of a periodic gait, 0.3 g forward: legs 2, 3, 4, 5, leg 4 near the
# rear of its CWV, then legs 2, 3, 5, 6 once leg 6 has replaced it at the front of its CWV (positions est.:
# the thesis's came from a gait simulator; 5 cm of body travel between the instants).
GAIT30 = [feet([2, 3, 4, 5], dx=[0.6, 0.2, -0.8, -0.2]), feet([2, 3, 4, 5], dx=[0.4, 0.0, -1.0, -0.4])]
GAIT31 = [feet([2, 3, 5, 6], dx=[0.2, -0.2, -0.6, 1.0]), feet([2, 3, 5, 6], dx=[0.0, -0.4, -0.8, 0.8])]
TILT25 = np.array([math.sin(math.radians(25)), 0.0, math.cos(math.radians(25))])   # terrain 25 deg the other way

CASES = {
    'fig21_list1': (LIST1, [-1800, 0, W, 0, 0, 0], None),
    'fig22_3legs_0.3g': (LIST1 + [[0.25, 0.2, 0], [0.25, -0.2, 0], [-0.25, 0.2, 0]], [-0.3 * W, 0, W, 0, 0, 0], None),
    'fig23_4legs_0.3g': (CORNERS4, [-0.3 * W, 0, W, 0, 0, 0], None),
    'fig24_rotation_3600Nm': (SIX, [0, 0, W, 0, 0, 3600], None),
    'fig27_terrain_normal_to_force': (CORNERS4, [-0.3 * W, 0, W, 0, 0, 0],
                                      np.array([-0.3, 0, 1.0]) / math.hypot(0.3, 1)),
    'fig28_29_terrain_25deg': (CORNERS4, [-0.2 * W, 0, W, 0, 0, 0], TILT25),
    'fig32_utility_6000N': (SIX, [6000, 0, W, 3000, 0, 0], None),
    **{f'fig30_legs2345_{k}': (at, [0.3 * W, 0, W, 0, 0, 0], None) for k, at in zip('ab', GAIT30)},
    **{f'fig31_legs2356_{k}': (at, [0.3 * W, 0, W, 0, 0, 0], None) for k, at in zip('ab', GAIT31)},
}


def interaction(feet, f):
    """(largest horizontal interaction force [N], largest angle [deg] between a pair's force difference
    and the line joining its feet, that pair (1-based positions in ``feet``)). Angles are counted as
    in 4.3.3: 90 deg is Kumar & Waldron's "zero interaction", 90 + x a difference x deg off it."""
    worst, angle, pair = 0.0, 0.0, None
    for i in range(len(feet)):
        for j in range(i + 1, len(feet)):
            d, e = f[i] - f[j], feet[i] - feet[j]
            worst = max(worst, abs(d[:2] @ e[:2]) / np.linalg.norm(e[:2]))
            cos = abs(d @ e) / (np.linalg.norm(d) * np.linalg.norm(e) or 1.0)
            a = 90.0 + math.degrees(math.asin(min(cos, 1.0)))
            if a > angle:
                angle, pair = a, (i + 1, j + 1)
    return worst, angle, pair


def claims() -> list[tuple[str, str, str]]:
    """What 4.3 says of its figures, and ours (two-phase, body plane unless said): (claim, thesis, ours)."""
    two = lambda at, wrench, **kw: D.two_phase(at, np.asarray(wrench, float), **kw)  # noqa: E731
    tilt = lambda f: np.degrees(np.arctan2(np.hypot(f[:, 0], f[:, 1]), f[:, 2]))  # noqa: E731
    f23 = two(CORNERS4, [-0.3 * W, 0, W, 0, 0, 0])
    f23_slow = two(CORNERS4, [-0.15 * W, 0, W, 0, 0, 0])
    f22 = two(CASES['fig22_3legs_0.3g'][0], [-0.3 * W, 0, W, 0, 0, 0])
    f29 = two(CORNERS4, [-0.2 * W, 0, W, 0, 0, 0], plane='force_normal')
    load = lambda gait: [two(at, [0.3 * W, 0, W, 0, 0, 0])[:, 2] for at in gait]  # noqa: E731
    l30, l31 = load(GAIT30), load(GAIT31)
    spread = lambda loads: max(np.std(z) / np.mean(z) for z in loads)  # noqa: E731
    hi, angle, pair = interaction(CORNERS4, f29)
    legs4 = (1, 4, 5, 6)
    return [
        ('Fig. 22: leg 4, alone on its side, carries most', 'leg 4, beyond its actuator',
         f'leg 4: {f22[1, 2]:.0f} N of {W:.0f} N'),
        ('Fig. 23: legs 5 and 6 nearly horizontal (angle from vertical)', 'both critical',
         f'leg 5 {tilt(f23)[2]:.0f} deg, leg 6 {tilt(f23)[3]:.0f} deg'),
        ('Fig. 23: leg 6 pulls upward', 'F_z < 0', f'leg 6 F_z = {f23[3, 2]:.0f} N (no leg pulls)'),
        ('Fig. 23 at 0.15 g: every force within 45 deg of the vertical', 'yes',
         f'largest {tilt(f23_slow).max():.0f} deg'),
        ('Fig. 29 (normal to the force): largest horizontal interaction', '1290 N', f'{hi:.0f} N'),
        ('Fig. 29: largest angle of a force difference to its feet\'s line', '101 deg (legs 1 and 3)',
         f'{angle:.0f} deg (legs {legs4[pair[0] - 1]} and {legs4[pair[1] - 1]})'),
        ('Fig. 30: the rear legs (4, 5) carry most', 'large loads',
         f'{sum(l30[0][2:]):.0f} N of {W:.0f} N on legs 4, 5'),
        ('Fig. 31: after leg 6 replaces leg 4 the load is more even (std / mean of F_z)', 'more even',
         f'{spread(l31):.2f} against {spread(l30):.2f}'),
    ]


def ratio_and_sum(feet, f, normal):
    local = f @ D.plane_rotation(normal).T
    if np.any(local[:, 2] <= 0.0):
        return math.inf, float(np.linalg.norm(f, axis=1).sum())        # a foot would have to pull
    ratio = np.max(np.hypot(local[:, 0], local[:, 1]) / local[:, 2])
    return float(ratio), float(np.linalg.norm(f, axis=1).sum())


def solve_all(feet, wrench, normal):
    feet, wrench = np.asarray(feet, float), np.asarray(wrench, float)
    out = {'pseudoinverse': D.pseudoinverse(feet, wrench)}
    for plane in D.PLANES:
        out[f'two_phase/{plane}'] = D.two_phase(feet, wrench, plane=plane, terrain_normal=normal)
    try:
        out['qp'] = D.qp(feet, wrench, terrain_normal=normal, mu=0.5, min_normal=0.0)
    except InfeasibleDistribution as exc:
        out['qp'] = exc
    return out


def table():
    rows = {}
    for name, (feet, wrench, normal) in CASES.items():
        feet = np.asarray(feet, float)
        n = D.terrain_normal_from_feet(feet) if normal is None else normal
        rows[name] = {}
        for method, f in solve_all(feet, wrench, normal).items():
            rows[name][method] = None if isinstance(f, Exception) else ratio_and_sum(feet, f, n)
    return rows


def plot(out_dir: pathlib.Path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    for name, (feet, wrench, normal) in CASES.items():
        feet = np.asarray(feet, float)
        sols = solve_all(feet, wrench, normal)
        fig, axes = plt.subplots(2, len(sols), figsize=(3.2 * len(sols), 6.4))
        for col, (method, f) in enumerate(sols.items()):
            side, top = axes[0, col], axes[1, col]
            side.set_title(method, fontsize=9)
            if isinstance(f, Exception):
                side.text(0.5, 0.5, 'infeasible', ha='center', transform=side.transAxes)
                continue
            s = 1 / 10000.0                                     # 1 m per 10 kN
            for p, v in zip(feet, f):
                side.annotate('', p[[0, 2]] + v[[0, 2]] * s, p[[0, 2]], arrowprops=dict(arrowstyle='->', color='C0'))
                top.annotate('', p[:2] + v[:2] * s * 5, p[:2], arrowprops=dict(arrowstyle='->', color='C1'))
            side.plot(feet[:, 0], feet[:, 2], 'ko', ms=4)
            top.plot(feet[:, 0], feet[:, 1], 'k*', ms=6)
            side.annotate('', np.array([0, 0]) + np.asarray(wrench)[[0, 2]] * s / 3, (0, 0),
                          arrowprops=dict(arrowstyle='->', ls='--', color='k'))
            n = D.terrain_normal_from_feet(feet) if normal is None else normal
            r, tot = ratio_and_sum(feet, f, n)
            top.set_title(f'max Ft/Fn {r:.2f}, sum|F| {tot / 1000:.1f} kN', fontsize=8)
            for ax in (side, top):
                ax.set_aspect('equal')
                ax.grid(alpha=0.3)
            side.set_xlim(-1.6, 1.6)
            side.set_ylim(-1.0, 1.0)
            top.set_xlim(-1.6, 1.6)
            top.set_ylim(-2.0, 2.0)
        axes[0, 0].set_ylabel('side view: z [m] (leg forces 1 m / 10 kN)')
        axes[1, 0].set_ylabel('top view: y [m] (horizontal x5)')
        fig.suptitle(name.replace('_', ' '))
        fig.tight_layout()
        fig.savefig(out_dir / f'{name}.png', dpi=80)
        plt.close(fig)


class Count(float):
    """A float that counts the arithmetic operations it takes part in."""

    ops = 0

    def _op(f):
        def g(self, other):
            Count.ops += 1
            return Count(f(float(self), float(other)))
        return g

    __add__ = __radd__ = _op(lambda a, b: a + b)
    __sub__ = _op(lambda a, b: a - b)
    __rsub__ = _op(lambda a, b: b - a)
    __mul__ = __rmul__ = _op(lambda a, b: a * b)
    __truediv__ = _op(lambda a, b: a / b)
    __rtruediv__ = _op(lambda a, b: b / a)

    def __neg__(self):
        return Count(-float(self))


def flop_count(n: int) -> int:
    """Operations of the two-phase hot path (body plane) for N feet, by instrumentation."""
    x = [Count(v) for v in SIX[:n, 0] + 0.01 * np.arange(n)]
    y = [Count(v) for v in SIX[:n, 1]]
    z = [Count(v) for v in SIX[:n, 2]]
    w = [Count(v) for v in (100.0, 50.0, W, 10.0, 20.0, 30.0)]
    Count.ops = 0
    sums = D.phase_sums(x, y)
    fx, fy = D.horizontal_phase(x, y, sums, w[0], w[1], w[5])
    tx = w[3] + sum((a * b for a, b in zip(z, fy)), Count(0.0))
    ty = w[4] - sum((a * b for a, b in zip(z, fx)), Count(0.0))
    D.vertical_phase(x, y, sums, w[2], tx, ty)
    return Count.ops


THESIS_TABLE2 = {3: (317, 223, 379), 4: (357, 284, 476), 5: (397, 345, 573), 6: (440, 406, 670)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', default='out/distribution', help='directory for the PNG figures')
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = table()
    methods = list(next(iter(rows.values())))
    print(f'{"case":32}' + ''.join(f'{m:>26}' for m in methods))
    for name, r in rows.items():
        cells = ''.join(f'{"infeasible":>26}' if v is None else f'{v[0]:>12.3f} {v[1] / 1000:>8.1f} kN  ' for v in r.values())
        print(f'{name:32}{cells}')
    print('(each cell: max tangential/normal ratio in the terrain frame, sum of |F|)')
    f29 = rows['fig28_29_terrain_25deg']
    print(f'Fig. 29: max ratio force_normal {f29["two_phase/force_normal"][0]:.3f} vs body {f29["two_phase/body"][0]:.3f}')
    print(f'\n{"what the thesis says":72} {"thesis":24} ours')
    for claim, thesis, ours in claims():
        print(f'{claim:72} {thesis:24} {ours}')
    print()
    plot(out)
    print(f'figures written to {out}/')
    print('Table 2 (flops of the two-phase body-plane method): N  ours  thesis  (Kumar-Waldron, normal-to-force)')
    for n in range(3, 7):
        kw, body, normal = THESIS_TABLE2[n]
        print(f'  {n}  {flop_count(n):4d}  {body:4d}  ({kw}, {normal})')


if __name__ == '__main__':
    main()

#!/usr/bin/env python3
"""How still a swinging foot is when the gait sets it down (docs/WALKING.md "Swing servo").

    python scripts/swing_transfer.py [--distance 0.45] [--duration SECONDS]

One leg lifted, its foot moved along the body's x axis in a smooth step of
the gait's transfer time, the machine standing on the others
(`mecant_bringup.offline.swing_transfer`). Prints, per leg, the foot's
largest speed over the ground and its largest distance from the goal 0.1-0.4 s
after the transfer (when the gait sets it down), for the position servo of
`mecant1.yaml` and, as the baseline measured in the same run, a simpler
servo (P + rate damping, the cylinders' hose
compliance on the rotary motor too).
"""
from __future__ import annotations

import argparse
import sys

from mecant_bringup.offline import BASELINE_SWING, swing_transfer, transfer_time
from mecant_config import params


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--distance', type=float, default=0.45, help='[m] along the body x axis')
    ap.add_argument('--duration', type=float, help='[s] of the transfer (default: the gait\'s, 60 %% of gait.swing_time)')
    args = ap.parse_args()
    ours, baseline = params.load(), params.load(overrides=BASELINE_SWING)
    args.duration = args.duration or transfer_time(ours)
    print(f'{args.distance} m in {args.duration} s; 0.1-0.4 s after the transfer:')
    print('leg | speed over ground [m/s] (baseline servo) | from goal [mm] (baseline servo) | speed ratio')
    for leg in range(1, 7):
        d = args.distance if leg > 2 else -args.distance   # front legs would leave their stroke forwards
        a, b = swing_transfer(ours, leg, d, args.duration), swing_transfer(baseline, leg, d, args.duration)
        print(f'{leg} | {a["residual_speed"]:.2f} ({b["residual_speed"]:.2f}) | {1e3 * a["error"]:.0f} '
              f'({1e3 * b["error"]:.0f}) | {a["residual_speed"] / b["residual_speed"]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

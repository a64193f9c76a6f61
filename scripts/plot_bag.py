#!/usr/bin/env python3
"""Thesis-style figures (Figs. 80-83, estimated vs true foot forces) and metrics from any run's bag.

    python scripts/plot_bag.py BAG [--out DIR] [--metrics altitude_steps,force_sum] [--settle 2] [--scene]

``--scene`` writes ``BAG/scene.mcap``: the live view's 3D scene, frames and plot records for
the bag's time (docs/VIEW.md); open it in Foxglove together with the bag's own ``.mcap``.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

from mecant_bringup import analysis as A


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('bag', type=pathlib.Path)
    ap.add_argument('--out', type=pathlib.Path)
    ap.add_argument('--metrics', default='', help=f'comma-separated, of: {", ".join(A.METRICS)}')
    ap.add_argument('--settle', type=float, default=2.0)
    ap.add_argument('--scene', action='store_true', help='write BAG/scene.mcap for Foxglove (the live view\'s scene)')
    ap.add_argument('--still', type=float, help='with --scene: the still scene.png at this time [s] (default: the end)')
    args = ap.parse_args()
    if args.scene:
        from mecant_bringup.scene_bag import scene_from_bag
        from mecant_config import params as P
        out = args.out or args.bag.parent / f'{args.bag.name}_plots'
        out.mkdir(parents=True, exist_ok=True)
        n = scene_from_bag(args.bag, args.bag / 'scene.mcap', P.load(), still_at=args.still, still=out / 'scene.png')
        print(f'{args.bag / "scene.mcap"}: {n} scenes; a still of the scene: {out / "scene.png"}')
    s = A.read_bag(args.bag)
    print(f'{args.bag}: {sum(s.topics.values())} messages on {len(s.topics)} topics, '
          f'{s.t[-1] - s.t[0] if len(s.t) else 0:.1f} s of truth')
    for name, (value, limit, ok, text) in A.evaluate(s, [m for m in args.metrics.split(',') if m],
                                                      args.settle).items():
        print(f'  {name:22s} {value:10.3f} {limit:8.3g}  {"PASS" if ok else "FAIL"}  {text}')
    out = args.out or args.bag.parent / f'{args.bag.name}_plots'
    for p in A.plot(s, out, args.bag.name):
        print(f'  {p}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

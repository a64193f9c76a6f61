#!/usr/bin/env python3
"""Identify the posture and velocity loops of the standing machine and print their gain and phase margins.

    python scripts/identify_loops.py [--delays 0,0.02] [--lifted none,3+4] [--axes altitude,roll,pitch,velocity]
                                     [--scenario flat]
                                     [--set NAME=VALUE ...] [--design] [--cache out/loops/plants.pkl]

For each transport delay (every hop alike) and support (six legs, or legs
lifted) it excites the standing machine's correction wrench with a stepped
sine on one axis (``mecant_bringup.loops.identify``, offline runner), and
prints the loop gain's margins as the loop runs (every term: stiffness,
damping and the thesis's rules) and those of the stiffness and damping terms
alone on the identified plant. ``--design`` then chooses the stiffness and
damping of each axis on the identified plants (roll and pitch: a pair on
four supporting legs and one on five and six): the largest loop gain at the
lowest frequency whose margins are at least 45 deg and 6 dB (plus 1 dB for
the identification) in every configuration, and prints them with their
predicted margins. The goal: >= 45 deg and >= 6 dB at 0 and 20 ms (the
posture loops and the velocity loop are counted apart).

The velocity loop (motion mode at a standstill, the x force excited) runs
with its P term alone; its "stiffness and damping" are walk mode's integral
gain and the P gain.
"""
from __future__ import annotations

import argparse
import itertools
import math
import pathlib
import pickle
import sys

import numpy as np

from mecant_body_ctrl.controller import velocity_loop_delay
from mecant_body_ctrl.posture import RATE_FILTER, attitude_gains, attitude_pair
from mecant_bringup import loops as L
from mecant_config import params as P
from mecant_config.timing import delays as hop_delays

GOAL_PM, GOAL_GM, SLACK = 45.0, 6.0, 1.0


def gains(p: dict, axis: str, legs: int = 6) -> tuple[float, float]:
    """The loop's (stiffness, damping) on ``legs`` supporting legs: for the velocity loop (integral
    gain, P gain)."""
    if axis == 'velocity':
        return p['body_control.velocity_integral_gain'], p['body_control.velocity_gain']
    if axis == 'altitude':
        return p['body_control.altitude_stiffness'], p['body_control.altitude_damping']
    k = 0 if axis == 'roll' else 1
    stiffness, damping = attitude_gains(p, legs)
    return float(stiffness[k]), float(damping[k])


def group(axis: str, legs: int) -> str:
    """The plants one pair of gains serves: the attitude's on four legs, or on more; the others' on all."""
    if axis in ('roll', 'pitch'):
        return f'{axis} on four legs' if attitude_pair(legs) else f'{axis} on five and six legs'
    return axis


def rate(p: dict, axis: str, r, damping: float) -> np.ndarray | float:
    """The damping's rate path on plant ``r``: the altitude's filtered finite difference; the gyro as
    it is; the velocity through the Smith predictor of the plant's transport (``r.round_trip``)."""
    if axis == 'altitude':
        return L.rate_filter(r.f, p['body_control.period'], RATE_FILTER)
    if axis == 'velocity':
        return L.smith_rate(r.f, damping, p['machine.mass'], r.round_trip)
    return 1.0


def fmt(m: dict) -> str:
    pm = 'none in band' if math.isnan(m['phase_margin']) else f'{m["phase_margin"]:5.1f} deg at {m["crossover"]:.2f} Hz'
    gm = 'none in band' if math.isnan(m['gain_margin']) else f'{m["gain_margin"]:5.1f} dB at {m["phase_crossover"]:.2f} Hz'
    return f'PM {pm:22s} GM {gm}'


def ok(m: dict, slack: float = 0.0) -> bool:
    return (math.isnan(m['phase_margin']) or m['phase_margin'] >= GOAL_PM) and \
        (math.isnan(m['gain_margin']) or m['gain_margin'] >= GOAL_GM + slack)


def design(p: dict, axis: str, legs: int, plants: list) -> tuple[float, float, list[dict]] | None:
    """Stiffness and damping on a grid: margins met in every configuration (with slack), then the
    largest loop gain at the lowest identified frequency."""
    k0, d0 = gains(p, axis, legs)
    best = None
    for ks, ds in itertools.product(np.geomspace(0.1, 4.0, 25), np.geomspace(0.05, 3.0, 25)):
        k, d = k0 * ks, d0 * ds
        ms = [L.margins(r.f, L.linear_loop(r, k, d, rate(p, axis, r, d))) for r in plants]
        if not all(ok(m, SLACK) for m in ms):
            continue
        low = min(abs(L.linear_loop(r, k, d, rate(p, axis, r, d))[0]) for r in plants)
        if best is None or low > best[0]:
            best = (low, k, d, ms)
    return None if best is None else best[1:]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--delays', default='0,0.02', help='transport delay per hop [s], comma-separated')
    ap.add_argument('--lifted', default='none,3+4', help='supports: none (six legs) or legs lifted, e.g. 3+4')
    ap.add_argument('--axes', default=','.join(L.AXES))
    ap.add_argument('--scenario', default='flat', help='the ground it stands on (forklift: leg 2 on a fork)')
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE')
    ap.add_argument('--design', action='store_true', help='choose stiffness and damping on the identified plants')
    ap.add_argument('--cache', type=pathlib.Path, help='keep the identified responses here (and reuse them)')
    args = ap.parse_args()
    overrides = P.parse_overrides(args.set)
    delays = [float(x) for x in args.delays.split(',')]
    supports = [() if s == 'none' else tuple(int(i) for i in s.split('+')) for s in args.lifted.split(',')]
    axes = args.axes.split(',')
    cache = pickle.loads(args.cache.read_bytes()) if args.cache and args.cache.exists() else {}
    plants: dict[str, tuple[str, int, list]] = {}   # one pair's group: its axis, legs, plants
    missed = {'posture': [0, 0], 'velocity': [0, 0]}   # loops missing the goal, loops
    for delay, lifted in itertools.product(delays, supports):
        p = P.load(overrides={**overrides, **hop_delays(delay)})
        for axis in axes:
            key = (args.scenario, delay, lifted, axis, tuple(sorted((k, repr(v)) for k, v in overrides.items())))
            if key not in cache:
                r = L.identify(p, axis, legs_lifted=lifted, scenario=args.scenario)
                r.samples = {}
                cache[key] = r
                if args.cache:
                    args.cache.parent.mkdir(parents=True, exist_ok=True)
                    args.cache.write_bytes(pickle.dumps(cache))
            r = cache[key]
            r.round_trip = velocity_loop_delay(p)
            legs = 6 - len(lifted)
            plants.setdefault(group(axis, legs), (axis, legs, []))[2].append(r)
            k, d = gains(p, axis, legs)
            run = L.margins(r.f, r.loop)
            lin = L.margins(r.f, L.linear_loop(r, k, d, rate(p, axis, r, d)))
            kind = missed['velocity' if axis == 'velocity' else 'posture']
            kind[0] += not ok(run)
            kind[1] += 1
            print(f'{axis:8s} {legs} legs {1e3 * delay:4.0f} ms  as it runs: {fmt(run)}')
            alone = 'P and walk mode\'s integral' if axis == 'velocity' else 'stiffness and damping alone'
            print(f'{"":8s} {"":6s} {"":7s} {alone}: {fmt(lin)}')
    p = P.load(overrides=overrides)
    if args.design:
        for name, (axis, legs, rs) in plants.items():
            got = design(p, axis, legs, rs)
            if got is None:
                print(f'{name}: no stiffness and damping on the grid meets the margins in every configuration')
                continue
            k, d, ms = got
            k0, d0 = gains(p, axis, legs)
            print(f'{name}: stiffness {k:.4g}, damping {d:.4g} (now {k0:.4g}, {d0:.4g})')
            for m in ms:
                print(f'    {fmt(m)}')
    for kind, (n, total) in missed.items():
        if total:
            print(f'margins goal (>= {GOAL_PM:g} deg, >= {GOAL_GM:g} dB) in the {kind} loops as they run: '
                  f'{"met in all" if not n else f"missed in {n} of"} {total}')
    return 0


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Random search of the body controller's rule parameters on closed-loop runs, without ROS.

    python scripts/tune_rules.py [--trials 60] [--seed 0] [--runs altitude_attitude,support_release]

The 14 rule parameters per axis (4.1.3) and the damping terms were estimated
from Figs. 9-10; this script plays the named run files on
:class:`mecant_bringup.offline.OfflineMachine` (the same modules as the ROS
graph, lock-step, several times faster than real time) for random parameter
sets around the current ones and prints every improvement of the summed
metric ratios (value / limit) with its metrics. It writes nothing: check a
candidate on the real graph with ``scripts/run_scenario.py`` before putting
it into the YAML (the graph's message delays make it a little less damped).
"""
from __future__ import annotations

import argparse
import json
import math

import numpy as np

from mecant_bringup import analysis as A
from mecant_bringup.offline import OfflineMachine
from mecant_bringup.runs import load_run
from mecant_config import params as P

SPREAD = (0.5, 2.0)                  # candidates from half to twice today's value ...
ZERO_RANGES = dict(alt_slope=(0.0, 1.5e5), att_slope=(0.0, 4e5), alt_d=(0.0, 2.5e4), att_d=(0.0, 2e4))  # ... or, at 0, these


def candidate(x0: dict, rng) -> dict:
    """A random candidate around today's parameters ``x0`` (:func:`current`)."""
    return {k: float(rng.uniform(*ZERO_RANGES[k]) if v == 0 else v * rng.uniform(*SPREAD)) for k, v in x0.items()}


def with_candidate(p: dict, x: dict) -> dict:
    """The parameters with candidate ``x`` applied to every support size: the attitude sets for 5 and 4
    legs 5 / 12 % stronger, the altitude sets' forces in proportion to the supporting legs (as in
    ``mecant1.yaml``); ``att_d`` is the roll damping, the pitch damping keeps today's ratio to it."""
    q = dict(p)
    for n, f in ((6, 1.0), (5, 1.05), (4, 1.12)):
        att, alt = list(p[f'body_control.rules_attitude_{n}']), list(p[f'body_control.rules_altitude_{n}'])
        att[1] = att[2] = x['att_acc'] * f
        att[5], att[7], att[12] = x['att_bd'], x['att_bf'] * f, x['att_slope'] * f
        legs = n / 6
        alt[1], alt[2] = x['alt_acc'] * legs, 0.7 * x['alt_acc'] * legs
        alt[5], alt[7], alt[12] = x['alt_bd'], x['alt_bf'] * legs, x['alt_slope'] * legs
        q[f'body_control.rules_attitude_{n}'], q[f'body_control.rules_altitude_{n}'] = att, alt
    roll, pitch = p['body_control.attitude_damping']
    q['body_control.attitude_damping'] = [x['att_d'], x['att_d'] * pitch / roll if roll else x['att_d']]
    q['body_control.altitude_damping'] = x['alt_d']
    return q


def current(p: dict) -> dict:
    att, alt = p['body_control.rules_attitude_6'], p['body_control.rules_altitude_6']
    return dict(att_acc=att[1], att_slope=att[12], att_bd=att[5], att_bf=att[7], att_d=p['body_control.attitude_damping'][0],
                alt_acc=alt[1], alt_bd=alt[5], alt_bf=alt[7], alt_slope=alt[12], alt_d=p['body_control.altitude_damping'])


def play(p: dict, run) -> dict:
    """Run ``run`` offline (the graph's computation) and evaluate its metrics."""
    m = OfflineMachine(p, run.scenario, run=run)
    rec, refs = [], []

    def each(t):
        tr = m.sim.truth()
        rec.append((t, tr.altitude, tr.roll, tr.pitch, *tr.position[:2]))
        refs.append(m.body.altitude_ref)
    try:
        m.run(run.duration, each)
    except ValueError:                 # attitude beyond plausibility: this candidate lost the machine
        return {'lost': (math.inf, 1.0, False, 'attitude out of range')}
    finally:
        m.close()
    r = np.array(rec)
    s = A.Series(t=r[:, 0], altitude=r[:, 1], roll=r[:, 2], pitch=r[:, 3], xy=r[:, 4:6], body_t=r[:, 0],
                 altitude_ref=np.array(refs))
    names = [n for n in run.metrics if n in ('attitude_recovery', 'altitude_steps', 'support_release', 'soft_soil',
                                             'stand_up', 'attitude_hold')]
    return A.evaluate(s, names, run.settle)


def score(results: dict) -> float:
    total = 0.0
    for _, (value, limit, _, _) in results.items():
        ratio = value / max(limit, 1e-3) if math.isfinite(value) else 10.0
        total += min(max(ratio, 0.0), 10.0)
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--trials', type=int, default=60)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--runs', default='altitude_attitude,support_release')
    args = ap.parse_args()
    p = P.load()
    runs = [load_run(n) for n in args.runs.split(',')]
    rng = np.random.default_rng(args.seed)
    best = math.inf
    for i in range(args.trials):
        x = current(p) if i == 0 else candidate(current(p), rng)
        q = with_candidate(p, x)
        results = {}
        for run in runs:
            results.update({f'{run.name}.{k}': v for k, v in play(q, run).items()})
        c = score(results)
        if c < best:
            best = c
            passed = sum(ok for _, _, ok, _ in results.values())
            print(f'trial {i}: score {c:.2f}, {passed}/{len(results)} metrics pass'
                  f'{" (current parameters)" if i == 0 else ""}')
            print('  ' + json.dumps({k: round(v, 4) for k, v in x.items()}))
            for name, (value, limit, ok, _) in results.items():
                print(f'    {name:40s} {value:8.3f} / {limit:g} {"PASS" if ok else "FAIL"}')


if __name__ == '__main__':
    main()

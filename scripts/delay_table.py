#!/usr/bin/env python3
"""Every run's metrics with every transport hop delayed alike: the delay table of docs/CLOSED_LOOP.md.

    python scripts/delay_table.py [RUN ...] [--delays 0,0.01,0.02] [--hops sensor,valve,state,command]
                                  [--seed N] [--jobs 2] [--offline] [--set NAME=VALUE ...]

Each run file (default: all) is played in one process (the deterministic
lockstep: the same numbers as offline and with one process per node) with
``transport.{sensor,valve,state,command}_delay`` (or the ``--hops`` given) set to each delay, recorded
to a bag under ``out/delays/``, and its metrics evaluated from the bag
(``--offline``: the no-ROS runner, the same computation, no bag). Prints
one Markdown table: each metric's value at each delay, and whether it passes.
Exit status 1 when any metric fails.
"""
from __future__ import annotations

import argparse
import multiprocessing
import pathlib
import shutil
import sys

from mecant_bringup import analysis as A
from mecant_bringup.runs import available_runs, load_run
from mecant_config import params as P
from mecant_config.timing import HOPS, delays as hop_delays


def case(job: tuple) -> tuple[str, float, dict]:
    """One run at one delay (in a worker process): {metric: (value, limit, ok, text)}."""
    name, delay, hops, seed, overrides, out, offline = job
    run = load_run(name)
    o = {**overrides, **hop_delays(delay, hops)}
    if offline:
        from mecant_bringup.offline import play
        return name, delay, A.evaluate(play(run, run.duration, seed=seed, overrides=o, series=True)[1],
                                       run.metrics, run.settle)
    from mecant_bringup.graph import record_run
    bag = pathlib.Path(out) / f'{run.name}_{int(round(delay * 1000))}ms_seed{seed}'
    shutil.rmtree(bag, ignore_errors=True)          # this case again: the new result replaces the old
    record_run(run, bag, seed=seed, overrides=o)
    return name, delay, A.evaluate(A.read_bag(bag), run.metrics, run.settle)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('runs', nargs='*')
    ap.add_argument('--delays', default='0,0.01,0.02', help='per-hop delays [s], comma-separated')
    ap.add_argument('--hops', default=','.join(HOPS), help='the hops delayed, comma-separated')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--out', default='out/delays')
    ap.add_argument('--offline', action='store_true', help='play offline (no ROS, no bags; the same numbers)')
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE')
    args = ap.parse_args()
    delays = [float(d) for d in args.delays.split(',')]
    hops = args.hops.split(',')
    if set(hops) - set(HOPS):
        ap.error(f'unknown hop in --hops {args.hops}: the hops are {", ".join(HOPS)}')
    names = args.runs or available_runs()
    jobs = [(n, d, hops, args.seed, P.parse_overrides(args.set), args.out, args.offline) for n in names for d in delays]
    pathlib.Path(args.out).mkdir(parents=True, exist_ok=True)
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = {(n, d): r for n, d, r in pool.imap_unordered(case, jobs)}
    head = ' | '.join(f'{1000 * d:g} ms' for d in delays)
    print(f'| run | metric | limit | {head} |')
    print('| --- | --- | --- |' + ' --- |' * len(delays))
    failed = 0
    for n in names:
        for metric in results[(n, delays[0])]:
            cells = []
            for d in delays:
                value, limit, ok, _ = results[(n, d)][metric]
                failed += not ok
                cells.append(f'{value:.3g}{"" if ok else " **FAIL**"}')
            print(f'| {n} | {metric} | {results[(n, delays[0])][metric][1]:.3g} | {" | ".join(cells)} |')
    print(f'\n{failed} metric(s) failing' if failed else '\nevery metric passes at every delay')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Print the truth digest of runs in the three modes: offline, one process, one process per node.

    python scripts/check_repeatable.py [RUN ...] [--duration S] [--seed N] [--repeat K] [--modes offline,graph,processes]
                                       [--set NAME=VALUE ...]

Each run file (default: every run) is played for ``--duration`` simulated
seconds (default 3) ``--repeat`` times in each mode; the digest hashes every
``/sim/truth/*`` message stamped up to the duration
(:mod:`mecant_bringup.digest`). Exit status 1 when any two digests of a run
differ: the deterministic lockstep makes a run a function of its run file,
seed and parameters alone.
"""
from __future__ import annotations

import argparse
import sys
import time

from mecant_bringup.digest import offline_digest
from mecant_bringup.graph import record_run
from mecant_bringup.processes import record_processes
from mecant_bringup.runs import available_runs, load_run
from mecant_config import params as P

MODES = {
    'offline': lambda run, d, seed, o: (None, [], offline_digest(run, d, seed=seed, overrides=o)),
    'graph': lambda run, d, seed, o: record_run(run, None, d, seed=seed, overrides=o),
    'processes': lambda run, d, seed, o: record_processes(run, None, d, seed=seed, overrides=o),
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('runs', nargs='*', help='run names or files (default: all)')
    ap.add_argument('--duration', type=float, default=3.0)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--repeat', type=int, default=1)
    ap.add_argument('--modes', default='offline,graph,processes')
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE')
    args = ap.parse_args()
    overrides = P.parse_overrides(args.set)
    modes = args.modes.split(',')
    bad = [m for m in modes if m not in MODES]
    if bad:
        ap.error(f'--modes: unknown {bad[0]!r} (offline, graph, processes)')
    failed = 0
    print(f'{"run":20s} {"mode":10s} {"digest":16s} {"wall [s]":>9s}')
    for name in args.runs or available_runs():
        run = load_run(name)
        seen = set()
        for mode in modes:
            for _ in range(args.repeat):
                start = time.monotonic()
                digest = MODES[mode](run, args.duration, args.seed, overrides)[2]
                print(f'{run.name:20s} {mode:10s} {digest:16s} {time.monotonic() - start:9.1f}', flush=True)
                seen.add(digest)
        if len(seen) > 1:
            failed += 1
            print(f'{run.name}: {len(seen)} different digests', flush=True)
    print('all digests equal' if not failed else f'{failed} runs differ between runs or modes')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())

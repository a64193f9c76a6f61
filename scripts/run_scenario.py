#!/usr/bin/env python3
"""Run a closed-loop MECANT I scenario: simulator, six leg controllers, body controller (the main job).

    python scripts/run_scenario.py NAME [--duration S] [--bag DIR] [--gui] [--processes [--controllers-via CMD]]
                                        [--seed N] [--realtime] [--view [HOST:]PORT]
                                        [--set body_control.altitude_damping=3000 ...]

Runs the named run of ``packages/mecant_bringup/runs/`` (or a path to your
own run file) to its end with a progress bar, records every topic to a
rosbag2 bag (MCAP), prints the run's metrics from the bag and writes the
thesis-style PNG plots next to it. In one process by default (faster than
real time, in lockstep); ``--processes`` starts one OS process per node.
``--view 8765`` serves the live Foxglove view while it runs
(docs/VIEW.md; with ``--realtime`` to watch at the machine's pace). ``--list`` shows the
runs; ``--set NAME=VALUE`` overrides a parameter of
``mecant1.yaml`` for this run (VALUE in YAML: ``0.5``, ``[1, 2, 3]``).
"""
from __future__ import annotations

import argparse
import pathlib
import shlex
import sys
import time

from mecant_bringup import analysis as A
from mecant_bringup.graph import record_run
from mecant_bringup.processes import record_processes
from mecant_bringup.runs import RunError, available_runs, load_run
from mecant_bringup.view import address
from mecant_config import params as P

HERE = pathlib.Path(__file__).resolve().parent


def progress(t: float, total: float, width: int = 40) -> None:
    if not sys.stderr.isatty():
        return
    k = int(width * min(1.0, t / total))
    sys.stderr.write(f'\r  [{"#" * k}{"." * (width - k)}] {t:6.2f} / {total:.1f} s sim')
    sys.stderr.flush()


def play(run, args, bag: pathlib.Path) -> tuple[float, str]:
    """The run in one process, or with ``--processes`` one OS process per node (this process
    then drives and records); prints the driver's log; returns (wall seconds, truth digest)."""
    kw = {'controllers_via': shlex.split(args.controllers_via)} if args.processes and args.controllers_via else {}
    record = record_processes if args.processes else record_run
    wall, log, digest = record(run, bag, args.duration, seed=args.seed, gui=args.gui, overrides=args.set,
                               real_time_factor=1.0 if args.realtime else 0.0,
                               progress=lambda t: progress(t, args.duration), view=args.view, **kw)
    for line in log:
        print(f'  {line}')
    return wall, digest


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('run', nargs='?', default='altitude_attitude', help='run name or path to a run file')
    ap.add_argument('--duration', type=float, help='simulated seconds (default: the run file\'s)')
    ap.add_argument('--bag', type=pathlib.Path, help='bag directory (default out/runs/NAME_<time>)')
    ap.add_argument('--gui', action='store_true', help='show the PyBullet window')
    ap.add_argument('--processes', action='store_true', help='one OS process per node')
    ap.add_argument('--controllers-via', metavar='CMD',
                    help='with --processes: start the leg and body controllers through CMD, which runs '
                         'their command lines as given with this environment (another host: "ip netns exec robot")')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--realtime', action='store_true', help='pace the simulation to wall time')
    ap.add_argument('--view', type=address, metavar='[HOST:]PORT',
                    help='serve the live Foxglove view (localhost unless HOST, e.g. 0.0.0.0:8765)')
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE',
                    help='override a machine parameter for this run (repeatable)')
    ap.add_argument('--list', action='store_true', help='list the runs and exit')
    ap.add_argument('--check', action='store_true', help='exit with status 1 when a metric fails')
    args = ap.parse_args()
    if args.list:
        for name in available_runs():
            print(f'{name:20s} {load_run(name).description}')
        return 0
    try:
        run = load_run(args.run)
    except RunError as exc:
        print(f'run_scenario: {exc}', file=sys.stderr)
        return 2
    try:
        args.set = P.parse_overrides(args.set)
    except ValueError as exc:
        print(f'run_scenario: {exc}', file=sys.stderr)
        return 2
    args.duration = args.duration or run.duration
    bag = args.bag or pathlib.Path('out/runs') / f'{run.name}_{time.strftime("%Y%m%d_%H%M%S")}'
    bag.parent.mkdir(parents=True, exist_ok=True)
    print(f'run {run.name!r}: {run.description}\n  scenario {run.scenario!r}, {args.duration:g} s, '
          f'{"one process per node" if args.processes else "one process"}, bag {bag}')
    wall, digest = play(run, args, bag)
    if sys.stderr.isatty():
        sys.stderr.write('\n')
    print(f'  {args.duration:g} s simulated in {wall:.1f} s wall (real-time factor {args.duration / wall:.2f})')
    print(f'  truth digest {digest} (seed {args.seed})')
    series = A.read_bag(bag)
    results = A.evaluate(series, run.metrics, run.settle)
    print(f'  {"metric":22s} {"value":>10s} {"limit":>8s}  result')
    failed = 0
    for name, (value, limit, ok, text) in results.items():
        failed += not ok
        print(f'  {name:22s} {value:10.3f} {limit:8.3g}  {"PASS" if ok else "FAIL"}  {text}')
    plots = A.plot(series, bag.parent / f'{bag.name}_plots', run.name)
    print(f'  plots: {", ".join(str(p) for p in plots)}')
    return 1 if failed and args.check else 0


if __name__ == '__main__':
    sys.exit(main())

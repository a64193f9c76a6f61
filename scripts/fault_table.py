#!/usr/bin/env python3
"""Measure how the machine meets its faults; print the fault table of docs/CLOSED_LOOP.md.

    python scripts/fault_table.py [--outside] [--set NAME=VALUE ...]

Plays each fault of :mod:`mecant_bringup.faults` on the offline runner (the
graph's computation: its digest equals the graph's) and the ``full_stick``
run file, and prints one Markdown row per fault: what is expected and what
the machine did. ``--outside`` adds the faults of
:mod:`mecant_bringup.outside`: the graph as processes and an own rclpy
client (about two minutes; ``test/test_faults.py`` asserts the same).
"""
from __future__ import annotations

import argparse
import shutil
import sys

from mecant_bringup import analysis as A
from mecant_bringup import faults as F
from mecant_bringup.graph import record_run
from mecant_bringup.runs import load_run
from mecant_config import params as P


def outside_rows(out: str) -> list[tuple[str, str, str]]:
    from mecant_bringup import outside as O
    rows = []
    r = O.killed_body_controller()
    rows.append(('body controller SIGKILLed (processes)', 'every leg holds; body within 20 mm and 1 deg',
                 f'{"all six hold" if r["holding"] else "NOT ALL HOLD"}; {1e3 * r["dz"]:.1f} mm, {r["attitude"]:.2f} deg'))
    r = O.rogue_command_publisher()
    rows.append(('a second publisher on leg_3/command: 2 s of bad and zero-force commands', 'named in the leg\'s '
                 'diagnostics; the leg supports again once it stops', f'{"named" if r["named"] else "NOT NAMED"}; '
                 f'back {r["back_after"]:.2f} s after; attitude <= {r["attitude"]:.2f} deg'))
    r = O.killed_leg_controller()
    rows.append(('leg controller 4 SIGKILLed, then restarted', 'dropped within 0.25 s, <= 5 deg, rejoins',
                 f'dropped after {r["dropped_after"]:.3f} s; {r["attitude"]:.2f} deg; rejoined '
                 f'{r["rejoined_after"]:.2f} s after the restart'))
    r = O.killed_joystick()
    rows.append(('joystick process killed with the enable button held', 'dead-man released 0.25 s after the last '
                 '/joy', f'released after {r["released_after"]:.3f} s'))
    r = O.starved_computer(out=out)
    rows.append(('both cores busy (support_release, processes, paced at real time)', 'the machine unchanged; the '
                 'simulator says it is slow', f'{r["duration"]:g} s in {r["wall"]:.1f} s wall; '
                 f'{"same truth digest" if r["same_digest"] else "DIGEST DIFFERS"}; '
                 f'{"said: " + r["message"] if r["said"] else "NOT SAID"}'))
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--set', action='append', default=[], metavar='NAME=VALUE')
    ap.add_argument('--out', default='out/faults', help='directory of the full_stick bag')
    ap.add_argument('--outside', action='store_true', help='also the faults from outside, on the graph as processes')
    args = ap.parse_args()
    p = P.load(overrides=P.parse_overrides(args.set))
    rows = []
    r = F.lost_body_controller(p)
    rows.append(('body controller lost (its commands stop)', 'every leg holds; body within 20 mm and 1 deg',
                 f'{"all six hold" if r["holding"] else "NOT ALL HOLD"}; {1e3 * r["displacement"]:.1f} mm, '
                 f'{r["attitude"]:.2f} deg; mean valve voltage {r["voltage"]:.3f} V'))
    r = F.bad_command_burst(p)
    rows.append(('2 s of bad commands on leg 3 (NaN, mode 9/255, 1e9 N)', 'refused (FAULT_BAD_INPUT), the leg '
                 'leaves the support and returns once they stop',
                 f'{"faulted" if r["faulted"] else "NOT FAULTED"}, {"left" if r["left_support"] else "STAYED"}; '
                 f'back {r["back_after"]:.2f} s after, {"stays" if r["stayed"] else "LEAVES AGAIN"}; '
                 f'attitude <= {r["attitude"]:.2f} deg'))
    r = F.deadman_silence(p)
    rows.append((f'joystick silent at {r["moving"]:.2f} m/s (motion mode)', 'velocity reference zero <= 0.5 s, '
                 'body stopped <= 1.0 s after the last /joy',
                 f'zero at {r["reference_zero"]:.2f} s, stopped at {r["stopped"]:.2f} s, '
                 f'{1e3 * r["went_on"]:.0f} mm on; sway {r["speed_after_1s"]:.3f} m/s after 1 s'))
    run = load_run('full_stick')
    bag = f'{args.out}/full_stick'
    shutil.rmtree(bag, ignore_errors=True)
    record_run(run, bag, overrides=P.parse_overrides(args.set))
    res = A.evaluate(A.read_bag(bag), run.metrics, run.settle)
    rows.append(('full stick forward for 8 s in motion mode (`full_stick`)', 'the body stops at the legs\' reach '
                 '(CWV), level (<= 3 deg)', '; '.join(text for _, _, _, text in res.values())))
    if args.outside:
        rows += outside_rows(args.out)
    print('| fault | expected | measured |')
    print('| --- | --- | --- |')
    for row in rows:
        print('| ' + ' | '.join(cell.replace('|', '\\|') for cell in row) + ' |')
    return 0


if __name__ == '__main__':
    sys.exit(main())

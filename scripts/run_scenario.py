#!/usr/bin/env python3
"""Run a named MECANT I scenario (the README's main job).

The PyBullet simulator and the leg controllers are not in the repository
yet, so no closed-loop scenario can run. Until they land this command runs
what exists and says so: the body controller's cycle on the nominal standing
support with the chosen distribution, a roll disturbance for the rule-based
attitude controller, and the thesis's distribution cases (List 1, Figs.
21-32, Table 2), writing their PNG figures under --out.
"""
import argparse
import pathlib
import subprocess
import sys

import numpy as np

from mecant_body_ctrl import distribution as D
from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_leg_ctrl import kinematics as K
from mecant_leg_ctrl import params

HERE = pathlib.Path(__file__).resolve().parent


def body_cycle_demo(duration: float) -> None:
    p = params.load()
    feet = np.asarray(p['machine.nominal_feet']).reshape(6, 3)
    hips = np.asarray(p['machine.hip_positions']).reshape(6, 3)
    geo = K.LegGeometry.from_params(p)
    for method in ('pseudoinverse', 'two_phase', 'qp'):
        bc = BodyController(p)
        bc.set_method(method)
        dt, roll_torques = p['body_control.period'], []
        for k in range(int(duration / dt)):
            t = k * dt
            legs = {i + 1: LegInput(feet[i], K.inverse(feet[i] - hips[i], geo), t) for i in range(6)}
            roll = np.radians(5.0) if 1.0 <= t < 2.0 else 0.0          # a 5 degree roll disturbance
            out = bc.step(t, legs, roll, 0.0, [0, 0, 0], Operator())
            roll_torques.append(out.wrench[3])
        fz = sum(f[2] for f in out.forces.values())
        print(f'  {method:14} last cycle: sum Fz {fz:8.1f} N, feasible {out.feasibility.feasible}, '
              f'max Ft/Fn {out.feasibility.max_ratio:.3f}, margin {out.feasibility.stability_margin:.2f} m, '
              f'roll torque during the 5 deg disturbance {min(roll_torques):.0f} N m')


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('scenario', nargs='?', default='altitude_attitude')
    ap.add_argument('--duration', type=float, default=3.0)
    ap.add_argument('--out', default='out')
    args, _ = ap.parse_known_args()
    print(f'scenario {args.scenario!r}: the simulator and leg controllers have not landed yet '
          '(issues 4, 5); running what exists instead.')
    print('List 1 (thesis 4.3), two-phase distribution of 12 kN weight and -1800 N along x [kN]:')
    f = D.two_phase([[0.715, 1.2115, -0.61], [0.0, -1.2115, -0.61], [-0.715, 1.2115, -0.61]],
                    [-1800, 0, 12000, 0, 0, 0])
    print(np.array2string(f.T / 1000, precision=4, suppress_small=True))
    print('Body-controller cycle on the nominal six-leg support:')
    body_cycle_demo(args.duration)
    return subprocess.call([sys.executable, str(HERE / 'distribution_figures.py'),
                            '--out', str(pathlib.Path(args.out) / 'distribution')])


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Cost of the actuator model and of the leg servo.

    python scripts/bench_leg.py

Prints the model's cost per simulated second for all 18 actuators at 1 kHz,
with the compiled kernel and, as the baseline measured in the same run, the
same kernel as plain Python; and the leg controller's cost per 40 ms servo
cycle (estimate, J^T, feedforward, PI) against its budget.
"""
from __future__ import annotations

import argparse

import time

import numpy as np

from mecant_config import params as P
from mecant_leg_ctrl.leg import Command, LegController, Reading, MODE_SUPPORT
from mecant_sim import hydraulics as H


def model_cost(p, compiled: bool, steps: int) -> float:
    """Wall seconds per simulated second for 18 actuators at 1 kHz."""
    m = H.HydraulicModel(H.ActuatorParams.from_params(p), compiled=compiled)
    m.set_state(0.1, 1000.0)
    u, xl, vl = np.full(18, 0.05), m.state.x.copy(), np.zeros(18)
    m.step(0.001, u, xl, vl)
    t0 = time.perf_counter()
    for _ in range(steps):
        m.step(0.001, u, xl, vl)
    return (time.perf_counter() - t0) / steps * 1000.0


def controller_cost(p, cycles: int = 3000) -> np.ndarray:
    leg = LegController(p, 1)
    pb = np.full(3, 5e6)
    times = np.empty(cycles)
    for k in range(cycles):
        t = k * 0.04
        r = Reading(t, np.array([0.15, 0.1, np.pi / 2]), np.zeros(3), np.full(3, 1.2e7) + 1e4 * np.sin(k), pb,
                    26.5e6)
        c = Command(t, 1, MODE_SUPPORT, np.array([100.0, 0.0, 2000.0 + 500 * (k // 50 % 2)]))
        t0 = time.perf_counter()
        leg.step(t, r, c, r)
        times[k] = time.perf_counter() - t0
    return times


def main():
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    p = P.load()
    fast = model_cost(p, True, 5000)
    slow = model_cost(p, False, 200)
    print(f'actuator model, 18 actuators at 1 kHz: {fast * 1e3:.1f} ms per simulated second compiled, '
          f'{slow * 1e3:.0f} ms as plain Python ({slow / fast:.0f}x)')
    c = controller_cost(p)
    print(f'leg servo cycle: {np.median(c) * 1e6:.0f} us median, {np.percentile(c, 99) * 1e6:.0f} us p99 '
          f'({p["leg_control.servo_period"] / np.median(c):.0f}x inside the 40 ms interval)')


if __name__ == '__main__':
    main()

#!/usr/bin/env python3
"""Benchmark the leg force distributions.

Prints, for N = 3..6 in one run, the median µs per call of the pseudoinverse
(numpy solve, and the full numpy.linalg.pinv baseline), two_phase for each
plane and qp (warm), their ratios against pinv measured in the same run, the
QP's p99, and the whole body-controller cycle. Targets:
two_phase body at N = 6 >= 5x faster than pinv and <= 15 µs; force_normal <=
2x body; qp median <= 300 µs, p99 <= 1 ms; controller cycle <= 2 ms median.
"""
import argparse
import statistics
import time

import numpy as np

from mecant_body_ctrl import distribution as D
from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_config import kinematics as K
from mecant_config import params


def timeit(fn, cases, repeat=3):
    samples = []
    for _ in range(repeat):
        for feet, wrench in cases:
            t = time.perf_counter_ns()
            fn(feet, wrench)
            samples.append((time.perf_counter_ns() - t) / 1e3)
    samples.sort()
    return statistics.median(samples), samples[int(0.99 * (len(samples) - 1))]


def cases(n, count=300, seed=0):
    rng = np.random.default_rng(seed + n)
    x = np.array([0.715, 0.715, 0.0, 0.0, -0.715, -0.715])
    y = np.array([1.2115, -1.2115] * 3)
    out = []
    for _ in range(count):
        idx = np.sort(rng.choice(6, n, replace=False))
        feet = np.c_[x[idx] + rng.uniform(-0.1, 0.1, n), y[idx] + rng.uniform(-0.1, 0.1, n),
                     rng.uniform(-0.65, -0.57, n)]
        out.append((feet, np.r_[rng.normal(0, 300, 2), 12000.0, rng.normal(0, 200, 3)]))
    return out


def pinv_full(feet, wrench):
    return (np.linalg.pinv(D.equilibrium_matrix(feet)) @ wrench).reshape(3, -1).T


def main():
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    rows = []
    print(f'{"N":>2} {"pinv":>8} {"pseudoinv":>9} {"2ph body":>9} {"2ph terr":>9} {"2ph fnorm":>9} '
          f'{"qp":>8} {"qp p99":>8} {"pinv/body":>9} {"fn/body":>8}')
    for n in range(3, 7):
        cs = cases(n)
        qp_cases = [c for c in cs if _qp_ok(c)]
        r = {
            'pinv': timeit(pinv_full, cs)[0],
            'pseudoinverse': timeit(D.pseudoinverse, cs)[0],
            'body': timeit(lambda f, w: D.two_phase(f, w, 'body'), cs)[0],
            'terrain': timeit(lambda f, w: D.two_phase(f, w, 'terrain'), cs)[0],
            'force_normal': timeit(lambda f, w: D.two_phase(f, w, 'force_normal'), cs)[0],
        }
        r['qp'], r['qp99'] = timeit(D.qp, qp_cases)
        rows.append((n, r))
        print(f'{n:>2} {r["pinv"]:8.1f} {r["pseudoinverse"]:9.1f} {r["body"]:9.1f} {r["terrain"]:9.1f} '
              f'{r["force_normal"]:9.1f} {r["qp"]:8.1f} {r["qp99"]:8.1f} {r["pinv"] / r["body"]:9.1f} '
              f'{r["force_normal"] / r["body"]:8.2f}')
    p = params.load()
    bc = BodyController(p)
    feet = np.asarray(p['machine.nominal_feet']).reshape(6, 3)
    hips = np.asarray(p['machine.hip_positions']).reshape(6, 3)
    geo = K.LegGeometry.from_params(p)
    cycle = {}
    for method in ('two_phase', 'qp'):
        bc.set_method(method)
        samples = []
        for k in range(400):
            t = 0.033 * k
            legs = {i + 1: LegInput(feet[i], K.inverse(feet[i] - hips[i], geo), t) for i in range(6)}
            t0 = time.perf_counter_ns()
            bc.step(t, legs, 0.01 * np.sin(k / 9), 0.0, [0, 0, 0], Operator())
            samples.append((time.perf_counter_ns() - t0) / 1e3)
        cycle[method] = statistics.median(samples[20:])
    n6 = rows[-1][1]
    print(f'body-controller cycle (reference + distribution + checks), median µs: '
          f'two_phase {cycle["two_phase"]:.0f}, qp {cycle["qp"]:.0f}')
    print(f'targets at N=6: pinv/two_phase(body) {n6["pinv"] / n6["body"]:.1f}x (>= 5), '
          f'two_phase(body) {n6["body"]:.1f} µs (<= 15), force_normal/body {n6["force_normal"] / n6["body"]:.2f} (<= 2), '
          f'qp {n6["qp"]:.0f} µs (<= 300), qp p99 {n6["qp99"]:.0f} µs (<= 1000), cycle {cycle["qp"]:.0f} µs (<= 2000)')


def _qp_ok(case):
    try:
        D.qp(*case)
        return True
    except Exception:
        return False


if __name__ == '__main__':
    main()

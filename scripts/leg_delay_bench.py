#!/usr/bin/env python3
"""The leg's force loop behind transport delays, with and without its dead-time predictor.

The vertical actuator of the standing machine (the bench of Fig. 65) under
its load-adaptive PI, each leg-side hop (sensors -> leg computer, leg
computer -> valve) delayed by 0, 10 and 20 ms, behind the leg spring and
behind a five times softer support (a foot on soft soil): a small step
(3 000 -> 3 200 N) and the large one of Fig. 65 (1 000 -> 6 000 N). Prints,
for the ankle force, the time to within 5 %, the overshoot and the
peak-to-peak over the last second (a limit cycle shows there).

    python scripts/leg_delay_bench.py
"""
import argparse

from mecant_bringup import experiments as E
from mecant_config import params


def main() -> None:
    argparse.ArgumentParser(description=__doc__.split('\n\n')[0]).parse_args()
    p = params.load()
    stiff = p['hydraulics.leg_stiffness'][1]
    print('delay per hop | support | predictor | 3000 -> 3200 N: reach, overshoot, p-p | '
          '1000 -> 6000 N: reach, overshoot, p-p')
    for delay in (0.0, 0.01, 0.02):
        for support, k in (('leg spring', None), ('soft (1/5)', stiff / 5)):
            for predictor in ((False, True) if delay else (False,)):
                cells = []
                for ref_from, ref_to in ((3000.0, 3200.0), (1000.0, 6000.0)):
                    r = E.delayed_step(p, delay, predictor, ref_from, ref_to, stiffness=k)
                    s = r['step']
                    cells.append(f'{1e3 * s["reach"]:5.0f} ms {100 * s["overshoot"]:6.1f} % {r["peak_to_peak"]:6.0f} N')
                print(f'{1e3 * delay:4.0f} ms | {support:10s} | {"on " if predictor else "off"} | ' + ' | '.join(cells),
                      flush=True)


if __name__ == '__main__':
    main()

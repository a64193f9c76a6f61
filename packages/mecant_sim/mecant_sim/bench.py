"""A one-actuator test bench: the simplified leg of Fig. 38 (thesis 5.1.1).

The actuator of :mod:`mecant_sim.hydraulics` pushes, through the leg spring
``k_leg``, a load expressed in piston coordinates: either a fixed support
(the test leg locked to its pedestal, 5.3.1; the loaded machine of Fig. 65)
or a mass with an external force law (the body share of Figs. 40-42 whose
mass doubles as the leg starts to lift the body; a foot in the air that
meets the ground, Figs. 60-63). A controller is sampled like the real leg
computer: pressures read every 10 ms, a new valve voltage every servo
interval through the DA converter. The "true" force is the force through
the leg spring: what the thesis's Kistler sensor at the ankle measured.

Used by the thesis-reproduction scripts, the tuner and the tests. Pure numpy.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .hydraulics import ActuatorParams, HydraulicModel, quantize

__all__ = ['Load', 'Sample', 'ActuatorBench', 'ground_load', 'lifted_body_load']


@dataclass
class Load:
    """What the leg spring pushes. ``mass=None``: a fixed support at ``x0``."""

    x0: float
    mass: float | None = None
    force: Callable[[float, float], float] = lambda x, v: 0.0  # external force on the load, +x [N]


@dataclass(frozen=True)
class Sample:
    """One reading of the leg computer's sensors (what LegSensors carries)."""

    t: float
    x: float
    v: float
    pa: float
    pb: float
    ps: float


def lifted_body_load(x0: float, weight: float, lift_from: float, lift_to: float, g: float = 9.81) -> Load:
    """Figs. 40-42: the body share ``weight`` [N, piston units] doubles between two positions."""

    def force(x, _v):
        share = np.clip((x - lift_from) / (lift_to - lift_from), 0.0, 1.0)
        return -weight * (1.0 + share)

    return Load(x0=x0, mass=weight / g, force=force)


def ground_load(x0: float, mass: float, weight: float, ground: float, stiffness: float, damping: float) -> Load:
    """A foot in the air (weight pulls it to +x) meeting ground at ``ground`` (Figs. 60-63)."""

    def force(x, v):
        pen = x - ground
        return weight - (stiffness * pen + damping * v if pen > 0 else 0.0)

    return Load(x0=x0, mass=mass, force=force)


class ActuatorBench:
    """Run one actuator against a :class:`Load` under a sampled controller."""

    def __init__(self, params: ActuatorParams, load: Load, *, x0: float, force0: float = 0.0,
                 dt: float = 0.001, servo: float = 0.04, sample: float = 0.01,
                 pressure_noise: float = 0.0, seed: int = 0, pb0: float | None = None,
                 sensor_delay: float = 0.0, valve_delay: float = 0.0):
        if params.n != 1:
            raise ValueError('the bench drives exactly one actuator')
        self.params, self.load, self.dt, self.servo, self.sample = params, load, dt, servo, sample
        # transport between the sensors and the controller, the controller and the valve [model steps]
        self.sensor_lag, self.valve_lag = (int(round(d / dt)) for d in (sensor_delay, valve_delay))
        self.model = HydraulicModel(params)
        self.model.set_state([x0], force0, pb=pb0)
        self.noise = pressure_noise
        self.rng = np.random.default_rng(seed)
        if load.mass is None:
            self.x_load, self.v_load = load.x0, 0.0
        else:  # start the load in equilibrium with the initial force through the spring
            self.x_load, self.v_load = x0 - force0 / params.k_leg[0], 0.0

    def _read(self, t: float) -> Sample:
        s = self.model.state
        n = self.rng.normal(0.0, self.noise, 2) if self.noise else (0.0, 0.0)
        return Sample(t, float(s.x[0]), float(s.v[0]), float(s.pa[0] + n[0]), float(s.pb[0] + n[1]), s.ps)

    def _advance_load(self, f_leg: float):
        if self.load.mass is None:
            return
        acc = (f_leg + self.load.force(self.x_load, self.v_load)) / self.load.mass
        self.v_load += acc * self.dt                     # symplectic Euler: stable for the stiff ground
        self.x_load += self.v_load * self.dt

    def run(self, controller: Callable[[float, Sample, Sample], float], duration: float) -> dict[str, np.ndarray]:
        """Simulate ``duration`` s; ``controller(t, now, ten_ms_ago) -> voltage``.

        With ``sensor_delay`` the controller gets the samples of that long ago,
        with ``valve_delay`` its voltage acts that much after its instant.
        Returns arrays at every model step: t, x, v, pa, pb, ps, u, force
        (hydraulic), true (through the leg spring), x_load.
        """
        steps = int(round(duration / self.dt))
        per_servo = max(1, int(round(self.servo / self.dt)))
        per_sample = max(1, int(round(self.sample / self.dt)))
        out = {k: np.empty(steps) for k in ('t', 'x', 'v', 'pa', 'pb', 'ps', 'u', 'force', 'true', 'x_load')}
        u, first = 0.0, self._read(0.0)
        # (model step, sample), oldest first: as many as the sensor lag spans, and two more
        samples = deque([(0, first)], maxlen=self.sensor_lag // per_sample + 3)
        sent = deque()                                    # (model step it acts from, voltage)
        a = self.params
        for i in range(steps):
            t = i * self.dt
            if i % per_sample == 0:
                samples.append((i, self._read(t)))
            if i % per_servo == 0:
                seen = [s for k, s in samples if k <= i - self.sensor_lag] or [first]
                voltage = controller(t, seen[-1], seen[-2] if len(seen) > 1 else seen[-1])
                sent.append((i + self.valve_lag, float(quantize(voltage, a.da_bits, a.voltage_limit))))
            while sent and sent[0][0] <= i:
                u = sent.popleft()[1]
            f_leg = float(self.model.step(self.dt, [u], self.x_load, self.v_load)[0])
            self._advance_load(f_leg)
            s = self.model.state
            for key, value in (('t', t + self.dt), ('x', s.x[0]), ('v', s.v[0]), ('pa', s.pa[0]),
                               ('pb', s.pb[0]), ('ps', s.ps), ('u', u), ('force', self.model.force()[0]),
                               ('true', f_leg), ('x_load', self.x_load)):
                out[key][i] = value
        return out

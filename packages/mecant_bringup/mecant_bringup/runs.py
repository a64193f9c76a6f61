"""Closed-loop runs: a simulator scenario plus a script of operator actions (``runs/*.yaml``).

A run file names the simulator scenario, the duration, the body mode, timed
events and a scripted joystick::

    name: altitude_attitude
    scenario: flat                 # mecant_sim scenario
    duration: 16.0                 # [s] simulated
    settle: 2.0                    # [s] at the start not counted by the metrics
    mode: stand                    # stand | motion | utility (body/set_mode at t = 0)
    events:                        # at sim time t:
      - {t: 2.5, altitude: 0.66}                       # body/set_altitude
      - {t: 7.5, push: {force: [0, 0, -5000], offset: [0, 1, 0], duration: 0.5}}   # sim/event PUSH
      - {t: 3.0, release_support: 2}                   # sim/event RELEASE_SUPPORT
      - {t: 3.0, soil: {patch: bog, value: 0.5}}       # sim/event SET_SOIL
      - {t: 4.0, mode: motion}                         # body/set_mode
      - {t: 0.2, lift: [3, 6]}                         # body/lift_legs ([] puts all down)
    joy:                           # sensor_msgs/Joy held from t until the next entry (sent every sample)
      - {t: 2.0, axes: [0.0, 0.5, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
    metrics: [attitude_recovery]   # names in mecant_bringup.analysis.METRICS

:class:`RunScript` gives the script's actions instant by instant;
:class:`mecant_bringup.driver.RunDriver` plays them through the graph's ROS
interfaces (services, ``/joy``), exactly what an operator's tools would do,
and :class:`mecant_bringup.offline.OfflineMachine` applies them directly.
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field

import numpy as np
import yaml

from mecant_sim.scenario import check_number, data_dir

__all__ = ['Run', 'RunError', 'RunScript', 'load_run', 'parse_run', 'available_runs', 'runs_dir', 'describe', 'MODES']

MODES = ('stand', 'motion', 'utility', 'walk')


class RunError(ValueError):
    """A run file is wrong; the message names the key."""


@dataclass
class Run:
    name: str
    scenario: str
    duration: float
    description: str = ''
    settle: float = 2.0
    mode: str = 'stand'
    events: list[dict] = field(default_factory=list)
    joy: list[dict] = field(default_factory=list)
    metrics: list[str] = field(default_factory=list)


def runs_dir() -> pathlib.Path:
    return data_dir('mecant_bringup', 'runs')


def available_runs() -> list[str]:
    return sorted(p.stem for p in runs_dir().glob('*.yaml'))


def _num(where, v, lo=-math.inf, hi=math.inf) -> float:
    return check_number(where, v, lo, hi, error=RunError)


EVENT_KEYS = ('altitude', 'push', 'release_support', 'soil', 'mode', 'lift')


def parse_run(d: dict, source: str = '<run>') -> Run:
    if not isinstance(d, dict):
        raise RunError(f'{source}: expected a mapping')
    allowed = ('name', 'description', 'scenario', 'duration', 'settle', 'mode', 'events', 'joy', 'metrics')
    for k in d:
        if k not in allowed:
            raise RunError(f'{k}: unknown key (allowed: {", ".join(allowed)})')
    for k in ('name', 'scenario'):
        if not isinstance(d.get(k), str) or not d[k]:
            raise RunError(f'{k}: a run needs a {k}')
    run = Run(d['name'], d['scenario'], _num('duration', d.get('duration'), 0.1, 3600.0),
              str(d.get('description', '')), _num('settle', d.get('settle', 2.0), 0.0, 60.0),
              d.get('mode', 'stand'))
    if run.mode not in MODES:
        raise RunError(f'mode: {run.mode!r} is not one of {", ".join(MODES)}')
    for i, e in enumerate(d.get('events', []) or []):
        keys = [k for k in e if k != 't']
        if len(keys) != 1 or keys[0] not in EVENT_KEYS:
            raise RunError(f'events[{i}]: needs t and one of {", ".join(EVENT_KEYS)}, got {sorted(e)}')
        _num(f'events[{i}].t', e.get('t'), 0.0, run.duration)
        if keys[0] == 'lift' and not (isinstance(e['lift'], list) and all(isinstance(i, int) for i in e['lift'])):
            raise RunError(f'events[{i}].lift: expected a list of leg ids, got {e["lift"]!r}')
        if keys[0] == 'mode' and e['mode'] not in MODES:
            raise RunError(f'events[{i}].mode: {e["mode"]!r} is not one of {", ".join(MODES)}')
        run.events.append(dict(e))
    for i, j in enumerate(d.get('joy', []) or []):
        _num(f'joy[{i}].t', j.get('t'), 0.0, run.duration)
        for k in ('axes', 'buttons'):
            if not isinstance(j.get(k), list):
                raise RunError(f'joy[{i}].{k}: expected a list')
        run.joy.append(dict(j))
    from .analysis import METRICS
    for m in d.get('metrics', []) or []:
        if m not in METRICS:
            raise RunError(f'metrics: {m!r} is not one of {", ".join(METRICS)}')
        run.metrics.append(m)
    run.events.sort(key=lambda e: e['t'])
    run.joy.sort(key=lambda j: j['t'])
    return run


def load_run(name_or_path: str) -> Run:
    path = pathlib.Path(name_or_path)
    if path.suffix != '.yaml':
        path = runs_dir() / f'{name_or_path}.yaml'
    if not path.exists():
        raise RunError(f'run: {name_or_path!r} not found (available: {", ".join(available_runs())})')
    return parse_run(yaml.safe_load(path.read_text()), str(path))


class RunScript:
    """A run's operator actions by instant, without ROS: what the run driver sends and the offline
    runner applies. :meth:`actions` is asked once per sensor sample, in time order."""

    NEUTRAL_JOY = ([0.0] * 8, [0] * 12)     # no stick, no button: the operator's message when the run has none

    def __init__(self, run: Run):
        self.run = run
        self.pending = list(run.events)
        self.joy_script = list(run.joy)
        self.joy_current = None
        self.started = False

    def actions(self, t: float) -> list[dict]:
        """The events due at sim time ``t`` [s] (the run's body mode first, at the first call)."""
        out = []
        if not self.started and self.run.mode != 'stand':
            out.append({'t': 0.0, 'mode': self.run.mode})
        self.started = True
        while self.pending and self.pending[0]['t'] <= t + 1e-9:
            out.append(self.pending.pop(0))
        return out

    def joy(self, t: float) -> tuple[list[float], list[int]]:
        """The joystick held at ``t``: axes (as float32, as sensor_msgs/Joy carries them), buttons."""
        while self.joy_script and self.joy_script[0]['t'] <= t + 1e-9:
            self.joy_current = self.joy_script.pop(0)
        if self.joy_current is None:
            axes, buttons = self.NEUTRAL_JOY
        else:
            axes, buttons = self.joy_current['axes'], self.joy_current['buttons']
        return [float(np.float32(a)) for a in axes], [int(b) for b in buttons]


def describe(e: dict) -> str:
    """A short name of an event, for the driver's log."""
    kind = next(k for k in e if k != 't')
    return f't={e["t"]:g} {"release" if kind == "release_support" else kind}'

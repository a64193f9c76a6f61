"""Scenario files: the terrain and the start of one simulated run (``scenarios/*.yaml``).

A scenario is data, not code. Every key is optional except ``name``::

    name: soft_soil
    description: one leg on a bog
    start: {altitude: 0.61, position: [0.0, 0.0], yaw: 0.0, stance: standing}   # or lying
    terrain:
      friction: 0.7                  # floor friction coefficient
      heightfield: {amplitude: 0.05, size: [12.0, 12.0], step: 0.25, seed: 1}    # random bumps
    patches:                         # rectangles: centre [x, y], size [sx, sy] (world, m)
      - {name: bog, kind: soil, centre: [0.7, 1.2], size: [1.0, 1.0], k_plastic: 1.3e+4, k_elastic: 2.0e+5, damping: 2.0e+3}
      - {name: ice, kind: slippery, centre: [0.0, -1.2], size: [1.0, 1.0], friction: 0.1}
      - {name: pit, kind: hole, centre: [-0.7, 1.2], size: [0.6, 0.6], depth: 0.3}
      - {name: fork, kind: support, centre: [0.7, -1.2], size: [0.5, 0.5], height: 0.1, leg: 2}
    sledge: {mass: 600.0, friction: 0.5, rope_length: 1.5, stiffness: 5.0e+4, attach: [-1.3, 0.0, 0.0]}
    noise: {pressure: 2.0e+4}        # overrides of the sim.noise.* parameters

Loading checks every key and value and raises :class:`ScenarioError` naming
the bad one. Pure Python.
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import yaml

from .terrain import Patch, Terrain

__all__ = ['Scenario', 'ScenarioError', 'load_scenario', 'scenario_dir', 'available']

KINDS = {'soil': ('k_plastic', 'k_elastic', 'damping', 'friction', 'cohesion', 'friction_angle', 'unit_weight'),
         'slippery': ('friction',),
         'hole': ('depth', 'friction'), 'support': ('height', 'leg', 'friction')}


class ScenarioError(ValueError):
    """A scenario file is wrong; the message names the key."""


@dataclass
class Sledge:
    mass: float = 600.0
    friction: float = 0.5
    rope_length: float = 1.5
    stiffness: float = 5.0e4
    attach: tuple[float, float, float] = (-1.3, 0.0, 0.0)


@dataclass
class Scenario:
    name: str
    description: str = ''
    altitude: float = 0.61
    position: tuple[float, float] = (0.0, 0.0)
    yaw: float = 0.0
    stance: str = 'standing'
    terrain: Terrain = field(default_factory=Terrain)
    sledge: Sledge | None = None
    noise: dict[str, float] = field(default_factory=dict)
    support_legs: dict[int, str] = field(default_factory=dict)   # leg id -> support patch name


def data_dir(package: str, folder: str) -> pathlib.Path:
    """``folder`` of ``package``: next to the source tree, else in the installed share."""
    import importlib
    here = pathlib.Path(importlib.import_module(package).__file__).resolve().parent.parent / folder
    if here.is_dir():
        return here
    from ament_index_python.packages import get_package_share_directory
    return pathlib.Path(get_package_share_directory(package)) / folder


def scenario_dir() -> pathlib.Path:
    """The scenarios shipped with mecant_sim (source tree or installed share)."""
    return data_dir('mecant_sim', 'scenarios')


def available() -> list[str]:
    return sorted(p.stem for p in scenario_dir().glob('*.yaml'))


def check_number(where: str, value: Any, lo: float = -math.inf, hi: float = math.inf,
                 error: type[ValueError] = ScenarioError) -> float:
    """``value`` as a float, or ``error`` naming ``where`` when it is not a finite number in [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise error(f'{where}: {value!r} is not a finite number')
    if not lo <= value <= hi:
        raise error(f'{where}: {value!r} is outside [{lo:g}, {hi:g}]')
    return float(value)


_num = check_number


def _vec(where: str, value: Any, n: int, lo=-math.inf, hi=math.inf) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise ScenarioError(f'{where}: expected a list of {n} numbers, got {value!r}')
    return tuple(_num(f'{where}[{i}]', v, lo, hi) for i, v in enumerate(value))


def _keys(where: str, d: Any, allowed: tuple[str, ...]) -> dict:
    if not isinstance(d, dict):
        raise ScenarioError(f'{where}: expected a mapping, got {d!r}')
    for k in d:
        if k not in allowed:
            raise ScenarioError(f'{where}.{k}: unknown key (allowed: {", ".join(allowed)})')
    return d


def _patch(i: int, d: Any) -> Patch:
    where = f'patches[{i}]'
    d = _keys(where, d, ('name', 'kind', 'centre', 'size', *sorted({k for v in KINDS.values() for k in v})))
    kind = d.get('kind')
    if kind not in KINDS:
        raise ScenarioError(f'{where}.kind: {kind!r} is not one of {", ".join(KINDS)}')
    for k in d:
        if k not in ('name', 'kind', 'centre', 'size') and k not in KINDS[kind]:
            raise ScenarioError(f'{where}.{k}: not a property of a {kind} patch')
    p = Patch(name=str(d.get('name', f'{kind}{i}')), kind=kind, centre=_vec(f'{where}.centre', d.get('centre'), 2),
              size=_vec(f'{where}.size', d.get('size'), 2, 0.01, 100.0))
    if 'friction' in d:
        p.friction = _num(f'{where}.friction', d['friction'], 0.0, 2.0)
    if kind == 'soil':
        p.k_plastic = _num(f'{where}.k_plastic', d.get('k_plastic'), 1e2, 1e8)
        p.k_elastic = _num(f'{where}.k_elastic', d.get('k_elastic', 10 * p.k_plastic), p.k_plastic, 1e9)
        p.damping = _num(f'{where}.damping', d.get('damping', 0.0), 0.0, 1e6)
        p.cohesion = _num(f'{where}.cohesion', d.get('cohesion', 0.0), 0.0, 1e6)                 # [Pa]
        p.friction_angle = _num(f'{where}.friction_angle', d.get('friction_angle', 0.0), 0.0, 50.0)   # [deg]
        p.unit_weight = _num(f'{where}.unit_weight', d.get('unit_weight', 0.0), 0.0, 3e4)       # [N/m^3]
    elif kind == 'hole':
        p.depth = _num(f'{where}.depth', d.get('depth'), 0.0, 5.0)
    elif kind == 'support':
        p.height = _num(f'{where}.height', d.get('height'), 0.0, 2.0)
    return p


def _heightfield(d: dict, where: str = 'terrain.heightfield'):
    d = _keys(where, d, ('amplitude', 'size', 'step', 'seed'))
    amp = _num(f'{where}.amplitude', d.get('amplitude', 0.05), 0.0, 1.0)
    size = _vec(f'{where}.size', d.get('size', [12.0, 12.0]), 2, 1.0, 200.0)
    step = _num(f'{where}.step', d.get('step', 0.25), 0.02, 5.0)
    rng = np.random.default_rng(int(_num(f'{where}.seed', d.get('seed', 0), 0, 2 ** 31)))
    cols, rows = int(size[0] / step) + 1, int(size[1] / step) + 1
    grid = rng.uniform(-amp, amp, (rows, cols))
    # smooth once so the bumps are a few cells wide
    kernel = np.ones((3, 3)) / 9.0
    padded = np.pad(grid, 1, mode='edge')
    grid = sum(kernel[i, j] * padded[i:i + rows, j:j + cols] for i in range(3) for j in range(3))
    return grid, (-size[0] / 2, -size[1] / 2), step


def parse(data: Any, source: str = '<scenario>') -> Scenario:
    d = _keys(source, data, ('name', 'description', 'start', 'terrain', 'patches', 'sledge', 'noise'))
    if not isinstance(d.get('name'), str) or not d['name']:
        raise ScenarioError(f'{source}: name: a scenario needs a name')
    s = Scenario(name=d['name'], description=str(d.get('description', '')))
    start = _keys('start', d.get('start', {}), ('altitude', 'position', 'yaw', 'stance'))
    s.altitude = _num('start.altitude', start.get('altitude', s.altitude), 0.2, 2.0)
    s.position = _vec('start.position', start.get('position', list(s.position)), 2)
    s.yaw = _num('start.yaw', start.get('yaw', 0.0), -math.pi, math.pi)
    s.stance = start.get('stance', 'standing')
    if s.stance not in ('standing', 'lying'):
        raise ScenarioError(f'start.stance: {s.stance!r} is not standing or lying')
    terrain = _keys('terrain', d.get('terrain', {}), ('friction', 'heightfield'))
    t = Terrain(friction=_num('terrain.friction', terrain.get('friction', 0.7), 0.0, 2.0))
    if 'heightfield' in terrain:
        t.grid, t.grid_origin, t.grid_step = _heightfield(terrain['heightfield'])
    patches = d.get('patches', [])
    if not isinstance(patches, list):
        raise ScenarioError(f'patches: expected a list, got {patches!r}')
    t.patches = [_patch(i, p) for i, p in enumerate(patches)]
    names = [p.name for p in t.patches]
    if len(set(names)) != len(names):
        raise ScenarioError(f'patches: names must be unique, got {names}')
    for i, raw in enumerate(patches):
        if raw.get('kind') == 'support' and 'leg' in raw:
            leg = raw['leg']
            if leg not in range(1, 7):
                raise ScenarioError(f'patches[{i}].leg: {leg!r} is not a leg 1..6')
            s.support_legs[int(leg)] = t.patches[i].name
    s.terrain = t
    if 'sledge' in d:
        sl = _keys('sledge', d['sledge'], ('mass', 'friction', 'rope_length', 'stiffness', 'attach'))
        s.sledge = Sledge(mass=_num('sledge.mass', sl.get('mass', 600.0), 1.0, 1e5),
                          friction=_num('sledge.friction', sl.get('friction', 0.5), 0.0, 2.0),
                          rope_length=_num('sledge.rope_length', sl.get('rope_length', 1.5), 0.1, 50.0),
                          stiffness=_num('sledge.stiffness', sl.get('stiffness', 5e4), 1e2, 1e7),
                          attach=_vec('sledge.attach', sl.get('attach', [-1.3, 0.0, 0.0]), 3))
    noise = _keys('noise', d.get('noise', {}), ('position', 'velocity', 'pressure', 'ripple', 'ripple_frequency',
                                                 'gyro', 'inclinometer', 'accelerometer'))
    s.noise = {k: _num(f'noise.{k}', v, 0.0, 1e9) for k, v in noise.items()}
    return s


def load_scenario(name_or_path: str) -> Scenario:
    """A scenario by name (``flat``) or path (``my.yaml``)."""
    path = pathlib.Path(name_or_path)
    if path.suffix != '.yaml':
        path = scenario_dir() / f'{name_or_path}.yaml'
    if not path.exists():
        raise ScenarioError(f'scenario: {name_or_path!r} not found (available: {", ".join(available())})')
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ScenarioError(f'{path}: not valid YAML: {exc}') from None
    return parse(data, str(path))

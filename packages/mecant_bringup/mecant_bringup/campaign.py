"""Campaigns: every run file x seed x scenario variant x parameter set, one table.

A campaign file (YAML, ``campaigns/*.yaml``)::

    name: schemes
    runs: [walk_flat, walk_soft]          # run files (mecant_bringup/runs)
    seeds: 10                             # 0..9, or a list [0, 3, 7]
    duration: 60.0                        # optional: seconds of each run (default: the run file's)
    variants:                             # the plant: named scenario changes (default: one, unchanged)
      - {name: nominal, seeded_terrain: true}
      - {name: softer, soil_stiffness: 0.7, friction: 0.9, set: {sim.noise.pressure: 3.0e+4}}
    parameters:                           # the controllers: named parameter overrides
      - {name: support, set: {body_control.leg_mode: support}}
      - {name: position, set: {body_control.leg_mode: position}}
    metrics: [walking, slip_ratio]        # optional: the run files' own metrics by default

A variant may scale the soil patches' stiffness (``soil_stiffness``) and the
floor friction (``friction``), give a heightfield the case's seed
(``seeded_terrain``), change any scenario key (``scenario``, merged into the
scenario file) and set parameters (``set``). Every ``set`` is checked against
the parameter schema when the campaign is loaded.

Each case runs on the offline runner (:class:`mecant_bringup.offline.OfflineMachine`):
its truth is bit for bit the graph's, in one process or one per node
(``scripts/check_repeatable.py``), so a case's numbers are the graph's at a
fraction of the cost. Its row holds the run file, seed, variant, parameter
set, overrides, code version (``git describe``), the truth digest and every
metric; a row is a function of its case, so re-running one case gives the
same numbers. Rows are appended to ``cases.jsonl`` as cases finish: an
interrupted campaign restarted runs only the missing cases. A case's key
holds a hash of the parameter file's values, so a changed YAML runs every
case again.

Cases go to any :class:`concurrent.futures.Executor`: a process pool sized to
the cores by default, or ``dask.distributed``'s (``Client(address).get_executor()``).
The tables and plots of a campaign's rows are :mod:`mecant_bringup.campaign_table`.
Pure Python with numpy; no rclpy.
"""
from __future__ import annotations

import copy
import hashlib
import json
import os
import pathlib
import subprocess
import time
from concurrent.futures import Executor, as_completed
from dataclasses import asdict, dataclass, field
from typing import Any, Callable

import yaml

from mecant_config import params as P

from . import analysis as A
from .runs import load_run

__all__ = ['Campaign', 'Case', 'CampaignError', 'load_campaign', 'expand', 'run_case', 'run_campaign',
           'read_rows', 'code_version', 'scenario_of', 'parse_campaign', 'WALKING_FIGURES']

WALKING_FIGURES = ('rms_roll', 'rms_pitch', 'max_attitude', 'altitude_error', 'interaction_force', 'energy',
                   'max_slip_ratio', 'touchdown_slip_ratio', 'belly_contacts', 'speed')


class CampaignError(ValueError):
    """A campaign file is wrong; the message names the key."""


@dataclass
class Variant:
    name: str
    set: dict = field(default_factory=dict)
    soil_stiffness: float = 1.0
    friction: float = 1.0
    seeded_terrain: bool = False
    scenario: dict = field(default_factory=dict)


@dataclass
class Campaign:
    name: str
    runs: list[str]
    seeds: list[int]
    variants: list[Variant]
    parameters: list[tuple[str, dict]]
    duration: float | None = None
    metrics: list[str] | None = None


@dataclass(frozen=True)
class Case:
    """One run of a campaign: everything its result depends on."""

    run: str
    seed: int
    variant: str
    parameters: str
    duration: float
    overrides: tuple            # ((name, value), ...) params: the variant's, then the parameter set's
    scenario: str               # the scenario, as JSON of its changes (see :func:`scenario_of`)
    metrics: tuple
    machine: str = ''           # hash of the parameter file's values: a changed YAML runs the case again

    @property
    def key(self) -> str:
        """A hash of everything the result depends on (not the code version)."""
        return hashlib.sha256(json.dumps(asdict(self), sort_keys=True, default=str).encode()).hexdigest()[:16]


def _name_list(where: str, items, kind: str) -> list[dict]:
    if not isinstance(items, list) or not items or not all(isinstance(e, dict) and 'name' in e for e in items):
        raise CampaignError(f'{where}: a non-empty list of {{name: ..., ...}} {kind}')
    names = [e['name'] for e in items]
    if len(set(names)) != len(names):
        raise CampaignError(f'{where}: names repeat: {names}')
    return items


def _checked_set(where: str, d) -> dict:
    if not isinstance(d, dict):
        raise CampaignError(f'{where}: a mapping of parameter names to values')
    try:
        P.load(overrides=d)
    except P.ParameterError as exc:
        raise CampaignError(f'{where}: {exc}') from None
    return dict(d)


def parse_campaign(d: Any, source: str = '<campaign>') -> Campaign:
    """A campaign from its YAML data; :class:`CampaignError` names the bad key."""
    if not isinstance(d, dict):
        raise CampaignError(f'{source}: a mapping')
    unknown = set(d) - {'name', 'description', 'runs', 'seeds', 'duration', 'variants', 'parameters', 'metrics'}
    if unknown:
        raise CampaignError(f'{source}: unknown key {sorted(unknown)[0]!r}')
    runs = d.get('runs')
    if not isinstance(runs, list) or not runs:
        raise CampaignError(f'{source}: runs: a non-empty list of run files')
    for r in runs:
        try:
            load_run(str(r))
        except ValueError as exc:
            raise CampaignError(f'{source}: runs: {exc}') from None
    seeds = d.get('seeds', 1)
    if isinstance(seeds, int) and not isinstance(seeds, bool) and seeds > 0:
        seeds = list(range(seeds))
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and s >= 0 for s in seeds):
        raise CampaignError(f'{source}: seeds: a count > 0 or a list of seeds >= 0')
    variants = []
    for k, e in enumerate(_name_list(f'{source}: variants', d.get('variants', [{'name': 'nominal'}]), 'variants')):
        where = f'{source}: variants[{k}]'
        bad = set(e) - {'name', 'set', 'soil_stiffness', 'friction', 'seeded_terrain', 'scenario'}
        if bad:
            raise CampaignError(f'{where}: unknown key {sorted(bad)[0]!r}')
        for f in ('soil_stiffness', 'friction'):
            v = e.get(f, 1.0)
            if not isinstance(v, (int, float)) or not 0.0 < v < 100.0:
                raise CampaignError(f'{where}.{f}: a factor in (0, 100), not {v!r}')
        variants.append(Variant(str(e['name']), _checked_set(f'{where}.set', e.get('set', {})),
                                float(e.get('soil_stiffness', 1.0)), float(e.get('friction', 1.0)),
                                bool(e.get('seeded_terrain', False)), dict(e.get('scenario', {}))))
    parameters = [(str(e['name']), _checked_set(f'{source}: parameters[{k}].set', e.get('set', {})))
                  for k, e in enumerate(_name_list(f'{source}: parameters', d.get('parameters', [{'name': 'default'}]),
                                                   'parameter sets'))]
    duration = d.get('duration')
    if duration is not None and (not isinstance(duration, (int, float)) or not 0 < duration <= 3600):
        raise CampaignError(f'{source}: duration: seconds in (0, 3600], not {duration!r}')
    metrics = d.get('metrics')
    if metrics is not None:
        bad = [m for m in metrics if m not in A.METRICS]
        if bad:
            raise CampaignError(f'{source}: metrics: unknown {bad[0]!r} (known: {", ".join(A.METRICS)})')
    if not isinstance(d.get('name'), str):
        raise CampaignError(f'{source}: name: a string')
    return Campaign(d['name'], [str(r) for r in runs], seeds, variants, parameters,
                    None if duration is None else float(duration), None if metrics is None else list(metrics))


def load_campaign(path: str | os.PathLike) -> Campaign:
    path = pathlib.Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise CampaignError(f'{path}: cannot read: {exc}') from None
    return parse_campaign(data, str(path))


def expand(c: Campaign) -> list[Case]:
    """The grid: runs x variants x parameter sets x seeds."""
    machine = hashlib.sha256(json.dumps(P.load(), sort_keys=True).encode()).hexdigest()[:16]
    cases = []
    for name in c.runs:
        run = load_run(name)
        for v in c.variants:
            for pname, pset in c.parameters:
                for seed in c.seeds:
                    changes = {'soil_stiffness': v.soil_stiffness, 'friction': v.friction,
                               'terrain_seed': seed if v.seeded_terrain else None, 'scenario': v.scenario}
                    cases.append(Case(name, seed, v.name, pname, c.duration or run.duration,
                                      tuple(sorted({**v.set, **pset}.items(), key=lambda kv: kv[0])),
                                      json.dumps(changes, sort_keys=True), tuple(c.metrics or run.metrics),
                                      machine))
    return cases


def _merge(base: dict, changes: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in changes.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def scenario_of(run_scenario: str, changes: str):
    """The run's scenario with a case's changes (soil and friction factors, terrain seed, merged keys)."""
    from mecant_sim.scenario import parse, scenario_dir
    path = scenario_dir() / f'{run_scenario}.yaml'
    ch = json.loads(changes)
    data = _merge(yaml.safe_load(path.read_text()), ch['scenario'])
    terrain = data.setdefault('terrain', {})
    terrain['friction'] = terrain.get('friction', 0.7) * ch['friction']
    if ch['terrain_seed'] is not None and 'heightfield' in terrain:
        terrain['heightfield']['seed'] = ch['terrain_seed']
    for patch in data.get('patches', []):
        if patch.get('kind') == 'soil':
            for k in ('k_plastic', 'k_elastic'):
                if k in patch:
                    patch[k] = patch[k] * ch['soil_stiffness']
    return parse(data, f'{path} (campaign variant)')


def run_case(case: Case, version: str = '') -> dict:
    """Play one case offline; its row: identity, overrides, version, digest, every metric, wall time."""
    from .offline import play
    run = load_run(case.run)
    t0 = time.perf_counter()
    row = {'key': case.key, 'run': case.run, 'seed': case.seed, 'variant': case.variant,
           'parameters': case.parameters, 'duration': case.duration, 'overrides': dict(case.overrides),
           'scenario_changes': json.loads(case.scenario), 'version': version}
    try:
        row['digest'], s = play(run, case.duration, seed=case.seed, overrides=dict(case.overrides),
                                scenario=scenario_of(run.scenario, case.scenario), series=True)
        metrics = A.evaluate(s, list(case.metrics), run.settle)
        row['metrics'] = {k: {'value': v[0], 'limit': v[1], 'ok': v[2]} for k, v in metrics.items()}
        if run.mode == 'walk':
            row['figures'] = {k: float(v) for k, v in A.walk_figures(s, run.settle).items() if k in WALKING_FIGURES}
        row['error'] = None
    except Exception as exc:     # noqa: BLE001 - a failed case is a result: counted, named, the campaign goes on
        row['error'] = f'{type(exc).__name__}: {exc}'
    row['wall'] = time.perf_counter() - t0
    return row


def read_rows(path: pathlib.Path) -> dict[str, dict]:
    """Finished cases by key (a torn last line from an interruption is skipped)."""
    rows = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            rows[r['key']] = r
    return rows


def code_version() -> str:
    """``git describe --always --dirty`` of the checkout, or 'unknown'."""
    try:
        return subprocess.run(['git', 'describe', '--always', '--dirty'], capture_output=True, text=True,
                              cwd=pathlib.Path(__file__).resolve().parent, timeout=10).stdout.strip() or 'unknown'
    except (OSError, subprocess.SubprocessError):
        return 'unknown'


def run_campaign(c: Campaign, out: pathlib.Path, executor: Executor, *, limit: int | None = None,
                 retry_failed: bool = False, progress: Callable[[int, int], Any] | None = None) -> tuple[int, int]:
    """Run the cases of ``c`` missing from ``out/cases.jsonl`` on ``executor``, appending each row as it
    finishes. ``limit``: at most this many new cases; ``retry_failed``: the cases that raised count as
    missing (their rows are dropped). ``progress(done, total)`` after each.
    Returns (cases run now, cases found done)."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / 'cases.jsonl'
    done = read_rows(path)
    if retry_failed and any(r['error'] for r in done.values()):
        done = {k: r for k, r in done.items() if not r['error']}
        tmp = path.with_suffix('.tmp')
        tmp.write_text(''.join(json.dumps(r, sort_keys=True) + '\n' for r in done.values()))
        tmp.replace(path)
    cases = expand(c)
    todo = [k for k in cases if k.key not in done]
    found = len(cases) - len(todo)            # rows of other parameter files stay, unused
    if limit is not None:
        todo = todo[:limit]
    version = code_version()
    futures = [executor.submit(run_case, case, version) for case in todo]
    with path.open('a') as f:
        for k, fut in enumerate(as_completed(futures), start=1):
            f.write(json.dumps(fut.result(), sort_keys=True) + '\n')
            f.flush()
            os.fsync(f.fileno())
            if progress is not None:
                progress(k, len(todo))
    return len(todo), found

"""Campaigns: the grid, resumption, the same table from a local pool and from a Dask cluster, the
offline runner's metrics against the graph's bag."""
import multiprocessing
import pathlib
from concurrent.futures import ProcessPoolExecutor

import pytest

from mecant_bringup import analysis as A
from mecant_bringup import campaign as C
from mecant_bringup.campaign_table import write_table
from mecant_bringup.graph import record_run
from mecant_bringup.runs import load_run
from mecant_config import params as P

ROOT = pathlib.Path(__file__).resolve().parents[1]
SMOKE = C.load_campaign(ROOT / 'campaigns' / 'smoke.yaml')


def pool(n=2):
    return ProcessPoolExecutor(n, mp_context=multiprocessing.get_context('spawn'))


def tables(out: pathlib.Path) -> tuple[str, str]:
    write_table(SMOKE, out)
    return (out / 'cases.csv').read_text(), (out / 'summary.md').read_text()


def test_the_grid_is_runs_by_variants_by_parameter_sets_by_seeds():
    c = C.parse_campaign({'name': 'g', 'runs': ['walk_flat', 'walk_soft'], 'seeds': 3,
                          'variants': [{'name': 'a'}, {'name': 'b', 'soil_stiffness': 0.5}],
                          'parameters': [{'name': 's', 'set': {'body_control.leg_mode': 'support'}}]})
    cases = C.expand(c)
    assert len(cases) == 2 * 2 * 1 * 3 and len({k.key for k in cases}) == len(cases)
    assert cases[0].metrics == tuple(load_run('walk_flat').metrics)
    assert dict(cases[0].overrides) == {'body_control.leg_mode': 'support'}


@pytest.mark.parametrize('path', sorted((ROOT / 'campaigns').glob('*.yaml')), ids=lambda p: p.stem)
def test_every_shipped_campaign_file_loads_and_names_its_cases(path):
    cases = C.expand(C.load_campaign(path))
    assert cases and len({k.key for k in cases}) == len(cases)


@pytest.mark.parametrize('bad, named', [
    ({'runs': ['walk_nowhere']}, 'walk_nowhere'),
    ({'seeds': -1}, 'seeds'),
    ({'parameters': [{'name': 'x', 'set': {'body_control.no_such_gain': 1.0}}]}, 'no_such_gain'),
    ({'parameters': [{'name': 'x', 'set': {'body_control.leg_mode': 'sideways'}}]}, 'leg_mode'),
    ({'variants': [{'name': 'v', 'soil_stiffness': 0.0}]}, 'soil_stiffness'),
    ({'variants': [{'name': 'v', 'mud': 1}]}, 'mud'),
    ({'metrics': ['happiness']}, 'happiness'),
    ({'colour': 'red'}, 'colour'),
])
def test_a_wrong_campaign_file_is_refused_naming_the_key(bad, named):
    with pytest.raises(C.CampaignError, match=named):
        C.parse_campaign({'name': 'bad', 'runs': ['walk_flat'], **bad})


def test_variants_change_the_scenario_they_name():
    soft = C.scenario_of('soft_path', '{"friction": 0.5, "scenario": {}, "soil_stiffness": 0.5, "terrain_seed": null}')
    base = C.scenario_of('soft_path', '{"friction": 1.0, "scenario": {}, "soil_stiffness": 1.0, "terrain_seed": null}')
    soil = [(a, b) for a, b in zip(base.terrain.patches, soft.terrain.patches) if a.kind == 'soil']
    assert soil and all(b.k_plastic == pytest.approx(0.5 * a.k_plastic) for a, b in soil)
    assert soft.terrain.friction == pytest.approx(0.5 * base.terrain.friction)
    seeded = [C.scenario_of('uneven', f'{{"friction": 1.0, "scenario": {{}}, "soil_stiffness": 1.0, '
                                      f'"terrain_seed": {s}}}') for s in (1, 2)]
    assert not (seeded[0].terrain.grid == seeded[1].terrain.grid).all()


def test_an_interrupted_campaign_runs_only_what_is_missing_and_a_case_rerun_alone_gives_its_row(tmp_path):
    with pool(1) as ex:
        assert C.run_campaign(SMOKE, tmp_path, ex, limit=1) == (1, 0)
        assert C.run_campaign(SMOKE, tmp_path, ex) == (1, 1)
        assert C.run_campaign(SMOKE, tmp_path, ex) == (0, 2)
    rows = C.read_rows(tmp_path / 'cases.jsonl')
    assert len(rows) == 2 and not any(r['error'] for r in rows.values())
    case = C.expand(SMOKE)[1]
    again = C.run_case(case, rows[case.key]['version'])
    assert again['digest'] == rows[case.key]['digest'] and again['metrics'] == rows[case.key]['metrics']


def test_a_dask_cluster_gives_the_local_pools_table(tmp_path):
    distributed = pytest.importorskip('distributed')
    with pool() as ex:
        C.run_campaign(SMOKE, tmp_path / 'local', ex)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        C.run_campaign(SMOKE, tmp_path / 'dask', client.get_executor(pure=False))
    local, dask = tables(tmp_path / 'local'), tables(tmp_path / 'dask')
    assert local == dask
    assert 'walk_flat | nominal | position | walk_speed' in local[1]
    assert (tmp_path / 'dask' / 'plots' / 'max_slip_ratio.png').stat().st_size > 1000


def test_the_offline_runner_gives_the_graphs_metrics(tmp_path):
    """Same truth bit for bit (scripts/check_repeatable.py), read from the bag at its own instants;
    the controllers' messages are at their receive times, a few ms off, so the figures agree to 1 %."""
    run = load_run('walk_soft')
    record_run(run, tmp_path / 'bag', 8.0)
    s = A.read_bag(tmp_path / 'bag')
    graph = A.walk_figures(s, run.settle)
    c = C.parse_campaign({'name': 'one', 'runs': ['walk_soft'], 'seeds': [0], 'duration': 8.0})
    row = C.run_case(C.expand(c)[0])
    assert row['error'] is None
    for k, v in row['figures'].items():
        assert v == pytest.approx(graph[k], rel=0.01, abs=1e-3), k
    assert {k: m['ok'] for k, m in row['metrics'].items()} == \
        {k: v[2] for k, v in A.evaluate(s, run.metrics, run.settle).items()}


def test_a_changed_parameter_file_runs_every_case_again(tmp_path, monkeypatch):
    """A case's key holds the parameter file's values: rows of another YAML are not reused."""
    before = {k.key for k in C.expand(SMOKE)}
    changed = tmp_path / 'p.yaml'
    changed.write_text(P.default_path().read_text().replace('valve_deadzone: 0.02', 'valve_deadzone: 0.03', 1))
    monkeypatch.setenv('MECANT_PARAMS', str(changed))
    after = {k.key for k in C.expand(SMOKE)}
    assert len(after) == len(before) and not after & before

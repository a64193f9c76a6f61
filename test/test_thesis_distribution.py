"""Thesis figures of 4.3 reproduced by scripts/distribution_figures.py."""
import importlib.util
import pathlib

import pytest

spec = importlib.util.spec_from_file_location(
    'distribution_figures', pathlib.Path(__file__).parents[1] / 'scripts' / 'distribution_figures.py')
figs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(figs)


def test_fig29_force_normal_plane_lowers_the_slip_risk():
    rows = figs.table()
    case = rows['fig28_29_terrain_25deg']
    assert case['two_phase/force_normal'][0] < case['two_phase/body'][0]
    assert case['two_phase/terrain'][0] > case['two_phase/body'][0]     # Fig. 28: "quite surprisingly"
    assert case['qp'] is None            # no force set inside mu = 0.5 exists: the QP says so


def test_plane_change_costs_little_energy():
    """4.3.1: changing the plane changes sum |F| by no more than 4 %."""
    for case in figs.table().values():
        body = case['two_phase/body'][1]
        for plane in ('terrain', 'force_normal'):
            assert case[f'two_phase/{plane}'][1] == pytest.approx(body, rel=0.04)


def test_qp_inside_the_pyramid_where_feasible():
    for name, case in figs.table().items():
        if case['qp'] is not None:
            # pyramid |Ft1|, |Ft2| <= mu Fn: the resultant ratio is at most sqrt(2) mu
            assert case['qp'][0] <= 0.5 * 2 ** 0.5 + 1e-3, name


@pytest.mark.parametrize('n', [3, 4, 5, 6])
def test_table2_flops_no_more_than_the_thesis(n):
    ours = figs.flop_count(n)
    assert ours <= figs.THESIS_TABLE2[n][1]
    assert figs.flop_count(n) - figs.flop_count(n - 1 if n > 3 else 3) in (0, 21)   # linear in N

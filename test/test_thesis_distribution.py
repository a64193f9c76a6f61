"""Thesis figures of 4.3 reproduced by scripts/distribution_figures.py."""
import importlib.util
import pathlib

import numpy as np
import pytest

from mecant_body_ctrl import distribution as D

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
    """4.3.1 on Fig. 27: changing the minimisation plane changes sum |F| by no more than 4 %."""
    case = figs.table()['fig27_terrain_normal_to_force']
    for plane in ('terrain', 'force_normal'):
        assert case[f'two_phase/{plane}'][1] == pytest.approx(case['two_phase/body'][1], rel=0.04)


def test_the_four_leg_worst_case_as_the_thesis_describes_it():
    """Fig. 23 (legs 1, 4, 5, 6 at the outermost CWV corners, -0.3 g): a rear leg's force nearly
    horizontal; at -0.15 g every force within 45 deg of the vertical (4.3)."""
    tilt = lambda f: np.degrees(np.arctan2(np.hypot(f[:, 0], f[:, 1]), f[:, 2]))  # noqa: E731
    fast = D.two_phase(figs.CORNERS4, np.array([-0.3 * figs.W, 0, figs.W, 0, 0, 0]))
    slow = D.two_phase(figs.CORNERS4, np.array([-0.15 * figs.W, 0, figs.W, 0, 0, 0]))
    assert figs.CORNERS4[2, 0] == figs.CORNERS4[3, 0]        # legs 5 and 6 at the same x
    assert tilt(fast)[2:].max() > 60.0
    assert tilt(slow).max() < 45.0


def test_fig29_interaction_angle_is_the_thesiss():
    """4.3.3: in Fig. 29 the largest angle between a pair's force difference and its feet's line is 101 deg."""
    f = D.two_phase(figs.CORNERS4, np.array([-0.2 * figs.W, 0, figs.W, 0, 0, 0]), plane='force_normal')
    _, angle, _ = figs.interaction(figs.CORNERS4, f)
    assert angle == pytest.approx(101.0, abs=3.0)


def test_figs30_31_rear_legs_carry_most_until_leg_6_takes_over():
    """Figs. 30-31 (0.3 g forward): legs 4, 5 carry most of the weight; with leg 6 instead of 4 the load is even."""
    wrench = np.array([0.3 * figs.W, 0, figs.W, 0, 0, 0])
    for at in figs.GAIT30:
        assert D.two_phase(at, wrench)[2:, 2].sum() > 0.6 * figs.W
    spread = [np.std(D.two_phase(at, wrench)[:, 2]) / (figs.W / 4) for at in figs.GAIT30 + figs.GAIT31]
    assert max(spread[2:]) < 0.5 * min(spread[:2])


def test_qp_inside_the_pyramid_where_feasible():
    for name, case in figs.table().items():
        if case['qp'] is not None:
            # pyramid |Ft1|, |Ft2| <= mu Fn: the resultant ratio is at most sqrt(2) mu
            assert case['qp'][0] <= 0.5 * 2 ** 0.5 + 1e-3, name


@pytest.mark.parametrize('n', [3, 4, 5, 6])
def test_table2_flops_no_more_than_the_thesis(n):
    assert figs.flop_count(n) <= figs.THESIS_TABLE2[n][1]


def test_table2_flops_grow_linearly_in_the_legs():
    """4.3: (30 N + 21) multiplications and (29 N + 13) additions: a constant cost per supporting leg."""
    counts = [figs.flop_count(n) for n in range(3, 7)]
    steps = {b - a for a, b in zip(counts, counts[1:])}
    assert len(steps) == 1 and 0 < steps.pop() <= 59

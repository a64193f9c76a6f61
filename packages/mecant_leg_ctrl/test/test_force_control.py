"""Force estimation, the four controllers and the friction feedforward (5.2-5.4)."""
import numpy as np
import pytest

from mecant_config import params
from mecant_config.timing import delays
from mecant_leg_ctrl import force_control as F

P = params.load()


def test_estimate_averages_now_and_10_ms_earlier():
    """Eq. 72 on the mean of two readings."""
    est = F.estimate_force([2e7], [1e6], [1e7], [3e6], 1e-3, 2e-3)
    assert est == pytest.approx([1.5e7 * 1e-3 - 2e6 * 2e-3])


def test_performance_index_is_eq_73():
    assert F.performance_index([1.0, -1.0, 2.0], k=0.1) == pytest.approx(6.0 + 0.1 * (2.0 + 3.0))


def pi(**kw):
    args = dict(p_gain=1e-4, table_force=[0.0, 1000.0, 5000.0], table_gain=[3e-3, 2e-3, 1e-3],
                integral_limit=2.0, reschedule=0.1, scale=np.ones(1))
    args.update(kw)
    return F.LoadAdaptivePI(**args)


def test_pi_interpolates_and_reschedules_only_on_10_percent_changes():
    c = pi()
    c.update([3000.0], [0.0], [0], [0], 0.04)
    assert c.i_gain[0] == pytest.approx(1.5e-3)
    c.update([3200.0], [0.0], [0], [0], 0.04)     # +6.7 %: keep the gain
    assert c.i_gain[0] == pytest.approx(1.5e-3)
    c.update([3400.0], [0.0], [0], [0], 0.04)     # +13 % from the scheduled 3000: re-schedule
    assert c.i_gain[0] == pytest.approx(np.interp(3400, [1000, 5000], [2e-3, 1e-3]))


def test_pi_integral_is_clamped_and_reported_saturated():
    c = pi()
    for _ in range(500):
        u = c.update([3000.0], [0.0], [0], [0], 0.04)
    assert c.integral[0] == pytest.approx(2.0) and c.saturated[0]
    assert u[0] == pytest.approx(2.0 + 1e-4 * 3000)


def test_pi_reset_is_bumpless():
    c = pi()
    c.reset([1.2])
    assert c.update([100.0], [100.0], [0], [0], 0.04)[0] == pytest.approx(1.2)


def test_axis_scale_maps_other_actuators_onto_the_vertical_table():
    c = pi(scale=np.array([1.0, 0.02]))
    c.update([3000.0, 60.0], [0.0, 0.0], [0, 0], [0, 0], 0.04)
    assert c.i_gain[1] == pytest.approx(c.i_gain[0] / 0.02)


def fuzzy():
    return F.FuzzyController([1100.0, 3600.0], [1e-3] * 3, [1e-4] * 3, [0.2] * 3, c=0.5, w=1.0, limit=5.0,
                             scale=np.ones(1))


def test_fuzzy_output_is_odd_and_zero_at_rest():
    c = fuzzy()
    assert c.relative_output(0.0, 0.0) == pytest.approx(0.0)
    for e, r in ((0.3, 0.2), (0.9, -0.4), (-0.5, 0.8)):
        assert c.relative_output(e, r) == pytest.approx(-c.relative_output(-e, -r))
    # estimate above the reference and rising -> negative output
    assert c.relative_output(1.0, 1.0) == pytest.approx(-1.0)


def test_fuzzy_areas_are_eq_74_and_75():
    """Only rule 1 (h = 1) and rule 2 (h = 0.5) fire: weights -1 and 0."""
    c = fuzzy()
    h1, h2 = 0.5, 0.5
    # e = 1 (e.p = 1), r = 0 (r.p = r.n = 0.5): r1 = min(1, .5), r2 = min(1, .5)
    a1 = h1 * (c.w - c.c * h1 / 2)
    a2 = h2 * c.c * (2 - h2)
    assert c.relative_output(1.0, 0.0) == pytest.approx(-a1 / (a1 + a2))


def test_fuzzy_output_is_added_to_the_previous_voltage():
    c = fuzzy()
    u1 = c.update([1000.0], [0.0], [0], [0], 0.04)[0]
    u2 = c.update([1000.0], [0.0], [0], [0], 0.04)[0]
    assert u1 > 0 and u2 > u1


def test_hybrid_is_eq_76():
    c = F.HybridController(1e-4, 20.0, scale=np.ones(1))
    assert c.update([1000.0], [400.0], [0.10], [0.12], 0.04)[0] == pytest.approx(1e-4 * 600 + 20 * 0.02)


def test_compliance_controller_shifts_the_position_reference():
    c = F.ComplianceController(4e-6, 2e-6, 0.885, 100.0, scale=np.ones(1))
    u = c.update([2000.0], [1000.0], [0.1], [0.1], 0.04)[0]
    assert u == pytest.approx(100.0 * 0.115 * (4e-6 + 2e-6) * 1000.0)


THESIS_TABLE3 = dict(classes=[260.0, 1100.0, 2100.0, 3600.0], change_limit=450.0,
                     small=[-190, 250, -120, 220, 25, 400, 100, 450],
                     large=[-80, -570, 420, -540, 370, 25, 375, 550])


def ff(**kw):
    args = dict(THESIS_TABLE3, duration=0.36, coulomb=[170.0], viscous=[1700.0], speed_threshold=0.02,
                speed_filter=1.0, scale=np.ones(1))
    args.update(kw)
    return F.FrictionFeedforward(**args)


@pytest.mark.parametrize('old, new, expected', [
    (2000.0, 2400.0, 450.0),     # small increase into "large < 3600"
    (2400.0, 2000.0, 25.0),      # small decrease into "med. < 2100"
    (1000.0, 3000.0, 550.0),     # large increase into "large"
    (3000.0, 700.0, 420.0),      # large decrease into "small < 1100"
    (-2000.0, -2400.0, -450.0),  # negative force: sign flipped
    (100.0, 200.0, 250.0),       # x small class
])
def test_table3_lookup(old, new, expected):
    assert ff().static_value(np.array([old]), np.array([new]))[0] == pytest.approx(expected)


def test_static_compensation_lasts_360_ms_after_a_change_at_rest():
    f = ff()
    f.update(0.0, [2000.0], [0.0])
    assert f.update(0.04, [2400.0], [0.0])[0] == pytest.approx(2850.0)
    assert f.update(0.36, [2400.0], [0.0])[0] == pytest.approx(2850.0)
    assert f.update(0.44, [2400.0], [0.0])[0] == pytest.approx(2400.0)


def test_viscous_compensation_only_along_the_reference_force():
    f = ff()
    f.update(0.0, [1000.0], [0.0])
    assert f.update(1.0, [1000.0], [0.3])[0] == pytest.approx(1000.0 + 170.0 + 1700.0 * 0.3)
    assert f.update(2.0, [1000.0], [-0.3])[0] == pytest.approx(1000.0)


def test_unknown_controller_is_refused_by_name():
    with pytest.raises(ValueError, match='leg_control.controller'):
        F.make_controller('pid', P)


@pytest.mark.parametrize('kind', F.CONTROLLERS)
def test_every_controller_is_built_from_the_parameters(kind):
    c = F.make_controller(kind, P)
    u = c.update(np.array([0.0, 1000.0, 0.0]), np.zeros(3), np.full(3, 0.1), np.full(3, 0.1), 0.04)
    assert u.shape == (3,) and u[1] > 0


def test_predictor_adds_what_the_voltages_in_transit_make():
    pr = F.DeadTimePredictor([1e5], window=0.02 + 0.04, period=0.04)   # 1.5 periods in transit
    pr.record([0.1])
    pr.record([0.2])
    # the newest P part for a whole period, the one before for the half period left of the window
    assert pr.correction()[0] == pytest.approx(1e5 * (0.2 * 0.04 + 0.1 * 0.02))
    pr.record([0.3])
    assert pr.correction()[0] == pytest.approx(1e5 * (0.3 * 0.04 + 0.2 * 0.02))   # the oldest has arrived
    pr.reset()
    assert pr.correction()[0] == 0.0


def test_pi_closes_on_estimate_plus_prediction_and_none_without_delay():
    assert F.make_predictor(P) is None                     # the machine's default transport: no delay
    delayed = {**P, **delays(0.02, ('sensor', 'valve'))}
    c = F.make_controller('pi', delayed, axes=(1,))
    assert c.predictor.window == pytest.approx(0.04)
    first = c.update([3000.0], [2000.0], [0], [0], 0.04)
    p_part = P['leg_control.pi_p_gain'] * 1000.0
    # the next cycle sees the same estimate, but the force the first voltage is making is counted
    predicted = 2000.0 + P['leg_control.predictor_rate'][1] * p_part * 0.04
    second = c.update([3000.0], [2000.0], [0], [0], 0.04)
    assert second[0] - c.integral[0] == pytest.approx(P['leg_control.pi_p_gain'] * (3000.0 - predicted))
    assert first[0] > second[0]

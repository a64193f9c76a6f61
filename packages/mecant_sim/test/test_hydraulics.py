"""The actuator model of 5.1.1 against its calibration targets and physical limits."""
import numpy as np
import pytest

from mecant_config import params
from mecant_sim.bench import ActuatorBench, Load
from mecant_sim.hydraulics import ActuatorParams, HydraulicModel, quantize

P = params.load()


def model(axes=(1,), **changes):
    return HydraulicModel(ActuatorParams.from_params(P, axes=axes).with_(**changes))


def test_table1_forces_at_295_bar_from_the_areas_fitted_at_260():
    """The areas are Table 1's 260 bar forces over 260 bar (1.2.1); its 295 bar column, held out, follows."""
    m = model(axes=(0, 1, 2))
    p = 29.5e6
    assert m.force(np.full(3, p), np.zeros(3)) == pytest.approx([18200, 25900, 478], rel=0.005)
    assert -m.force(np.zeros(3), np.full(3, p))[0] == pytest.approx(12250, rel=0.005)


def test_da_converter_has_12_bit_steps_and_clips():
    assert quantize(0.001, 12, 5.0) == 0.0
    assert quantize(0.0013, 12, 5.0) == pytest.approx(10 / 4096)
    assert quantize([7.0, -9.0], 12, 5.0).tolist() == [5.0, -5.0]


def test_stiction_holds_the_piston_until_breakaway():
    a = ActuatorParams.from_params(P, axes=(1,))
    m = HydraulicModel(a)
    m.set_state([0.1], 0.0)
    for force, moves in ((0.8 * a.stiction[0], False), (2.0 * a.stiction[0], True)):
        m.set_state([0.1], force)
        m.state.pa[:] = (force + m.state.pb * a.area_b) / a.area_a
        x0 = m.state.x[0]
        for _ in range(5):   # a few ms: valves closed, pressures barely change
            m.step(0.001, [0.0], [0.1 - 0.0 / a.k_leg[0]], [0.0])
        assert (abs(m.state.x[0] - x0) > 1e-6) == moves


def test_cavitation_floor_when_a_load_drags_a_closed_valve():
    """Fig. 42: an expanding chamber fed by nothing stays at vapour pressure, never below."""
    a = ActuatorParams.from_params(P, axes=(1,))
    bench = ActuatorBench(a, Load(x0=0.1, mass=300.0, force=lambda x, v: -30000.0), x0=0.1, force0=0.0, pb0=1e5)
    out = bench.run(lambda t, n, pv: 5.0, 0.3)   # valve drives the a-side: b drains, load drags -x
    vapour = P['hydraulics.vapour_pressure']
    plateau = out['pb'] <= vapour + 1.0
    assert plateau.sum() * bench.dt > 0.05                  # the chamber sits on the plateau, not one sample
    assert out['v'][plateau].min() < 0.0                 # while the load drags the piston on


def test_end_stops_cut_the_motion():
    a = ActuatorParams.from_params(P, axes=(1,))
    bench = ActuatorBench(a, Load(x0=a.hi[0] - 0.01, mass=50.0), x0=a.hi[0] - 0.01)
    out = bench.run(lambda t, n, pv: 5.0, 0.5)
    assert out['x'].max() <= a.hi[0] + 1e-12
    assert out['x'][-1] == pytest.approx(a.hi[0]) and out['v'][-1] == 0.0


def test_supply_sags_when_the_valves_ask_more_than_the_pump():
    m = model(axes=(0, 1) * 6)
    m.set_state(0.05, 0.0)
    for _ in range(300):   # every piston driven open against nothing
        m.step(0.001, np.full(12, 5.0), m.state.x - 0.0, m.state.v)
    assert m.state.flow > P['hydraulics.pump_flow']
    assert m.state.ps < 0.9 * P['hydraulics.supply_pressure']


def test_pressure_derivatives_follow_valve_direction():
    """Positive voltage fills a and empties b (Eq. 65-66); negative the reverse (Eq. 67-68)."""
    from mecant_sim.hydraulics import chamber_rates
    a = ActuatorParams.from_params(P, axes=(1,))
    mid = a.supply / 2
    dpa, dpb = chamber_rates(a, 0, 1.0, mid, mid, a.supply)
    assert dpa > 0 > dpb
    dpa, dpb = chamber_rates(a, 0, -1.0, mid, mid, a.supply)
    assert dpa < 0 < dpb
    # a chamber above the supply pushes oil back into it (flow reversal)
    dpa, _ = chamber_rates(a, 0, 1.0, 1.1 * a.supply, mid, a.supply)
    assert dpa < 0


def test_vectorised_actuators_are_independent_and_identical_to_singles():
    many = model(axes=(1, 1, 1))
    many.set_state([0.05, 0.1, 0.15], [1000.0, 2000.0, 3000.0])
    singles = []
    for x, f in ((0.05, 1000.0), (0.1, 2000.0), (0.15, 3000.0)):
        m = model()
        m.set_state([x], f)
        singles.append(m)
    for _ in range(200):
        many.step(0.001, [0.3, -0.2, 0.1], [0.05, 0.1, 0.15], [0.0, 0.0, 0.0])
        for m, u, x in zip(singles, (0.3, -0.2, 0.1), (0.05, 0.1, 0.15)):
            m.step(0.001, [u], [x], [0.0])
    # the supply is shared, so compare with a tolerance on pressures
    assert many.state.x == pytest.approx([m.state.x[0] for m in singles], abs=1e-4)


def test_hose_compliance_is_per_axis_and_slows_the_pressure_rise():
    """dV_hose (Eq. 65-68) per chamber and axis. The rotary motor's is its hoses' own expansion
    (docs/HYDRAULICS.md: 3 m of 1/2" hose, ~0.7 cm^3/m per 100 bar); integrated, a blocked motor's
    chamber takes longer to rise 20 bar with the cylinders' lumped compliance, by their ratio."""
    a = ActuatorParams.from_params(P, axes=(0, 1, 2))
    assert a.hose_c[2] == pytest.approx(3.0 * 0.7e-6 / 1e7, rel=0.1)

    def rise_time(params):
        m = HydraulicModel(params)
        m.set_state(0.5 * (params.lo + params.hi), 0.0, pb=5e6)
        start, t = m.state.pa[2], 0.0
        while m.state.pa[2] < start + 2e6:
            m.step(1e-5, [0.0, 0.0, 0.3], m.state.x.copy(), np.zeros(3))   # held: the load does not move
            t += 1e-5
        return t
    own, lumped = rise_time(a), rise_time(a.with_(hose_c=np.full(3, P['hydraulics.hose_compliance'][1])))
    oil = (P['hydraulics.hose_volume'] + a.area_a[2] * 0.5 * (a.hi[2] - a.lo[2])) / P['hydraulics.bulk_modulus']
    assert lumped / own == pytest.approx((oil + P['hydraulics.hose_compliance'][1]) / (oil + a.hose_c[2]), rel=0.15)


def test_a_mass_pushed_through_the_stiff_leg_spring_converges_in_the_step():
    """The load receives the leg-spring force over the step (RK4-weighted), so a mass driven through
    the stiff spring moves alike at the simulator's 1 ms and at a quarter of it (the force at the end
    of the step alone gives a 10 % first-order error here)."""
    a = ActuatorParams.from_params(params.test_leg(P), axes=(1,))
    moved = []
    for dt in (1e-3, 2.5e-4):
        bench = ActuatorBench(a, Load(x0=0.05, mass=50.0), x0=0.05, force0=0.0, dt=dt)
        moved.append(bench.run(lambda t, now, prev: 3.0, 0.2)['x'][-1] - 0.05)
    assert moved[0] > 0.02
    assert moved[0] == pytest.approx(moved[1], rel=1e-3)


def test_the_test_leg_pushes_table_1s_120_bar_forces():
    """Table 1's third column: Hor+ 7 400 N, Hor- 3 600 N, Ver+ 3 600 N, Rot 144 N m at 120 bar."""
    leg = params.test_leg(P)
    m = HydraulicModel(ActuatorParams.from_params(leg, axes=(0, 1, 2)))
    p = leg['hydraulics.supply_pressure']
    assert p == pytest.approx(120e5)
    assert m.force(np.full(3, p), np.zeros(3)) == pytest.approx([7400, 3600, 144], rel=0.005)
    assert -m.force(np.zeros(3), np.full(3, p))[0] == pytest.approx(3600, rel=0.005)

"""Thesis Ch. 5 figures reproduced on the actuator model (scripts/hydraulics_figures.py prints them)."""
import numpy as np
import pytest

from mecant_config import params
from mecant_bringup import experiments as E

P = params.load()
TEST_LEG = params.test_leg(P)


def test_fig40_42_force_settles_on_the_reference_where_the_load_balances_it():
    """On the test leg, whose 3 600 N ceiling is 250 N above the reference: the estimate runs up to
    the ceiling, the larger chamber cavitates (the thesis: 0.45 s), then the force returns to the
    reference where the load balances it (the thesis's within 2 s, ours by 5 s: docs/HYDRAULICS.md)."""
    r = E.fig40_lift(P)
    assert r['final_estimate'] == pytest.approx(3347.0, rel=0.02)
    assert r['peak_estimate'] > 3347.0 * 1.05            # "rapidly exceeds the reference, gradually returns"
    assert 0.1 < r['cavitation_time'] < 0.9              # the thesis's 0.45 s plateau, within a factor of two
    spring = 3347.0 / P['hydraulics.leg_stiffness'][1]
    assert r['final_position'] == pytest.approx(r['equilibrium_position'] + spring, abs=1.5e-3)


def test_fig65_step_reaches_the_reference_as_fast_as_the_thesis():
    """MECANT I's leg: the estimate within 5 % after 100 ms, within the servo interval it is sampled at
    (40 ms), the ankle force by 160 ms; the ankle "much more stable" than the estimate: steady within
    5 % after 0.5 s, its overshoot below the estimate's."""
    r = E.fig65_step(P)
    servo = P['leg_control.servo_period']
    assert abs(r['estimate']['reach'] - 0.10) <= servo + 1e-9
    assert r['truth']['reach'] <= 0.16 + 1e-9
    assert r['truth']['settle'] <= 0.5
    assert r['truth']['overshoot'] < r['estimate']['overshoot']


def test_fig65_a_body_that_gives_under_the_leg_slows_the_estimate_not_the_ankle():
    """One candidate for the thesis's ankle lag, measured: the body on the five other legs, locked,
    is a mass on a spring softer than the leg's (a few Hz); behind it the estimate comes later
    than on rigid support, and later than the ankle, not earlier (docs/HYDRAULICS.md)."""
    mass, stiffness = E.body_give(P)
    kv2 = P['leg.k_v'] ** 2
    assert 0.05 * P['machine.mass'] < mass / kv2 < P['machine.mass']    # a share of the body at one foot
    assert stiffness < P['hydraulics.leg_stiffness'][1]
    assert 2.0 < np.sqrt(stiffness / mass) / (2 * np.pi) < 10.0
    rigid, give = E.fig65_step(P), E.fig65_step(P, support=(mass, stiffness))
    assert give['estimate']['reach'] > rigid['estimate']['reach'] + 0.1
    assert give['truth']['reach'] < give['estimate']['reach']


def test_fig67_68_friction_feedforward_cuts_the_mean_error_by_a_fifth():
    off, on = E.fig67_sequence(P, False), E.fig67_sequence(P, True)
    assert on['mae'] <= 0.8 * off['mae']


def test_fig60_63_leg_in_the_air_moves_down_with_its_integral_clamped_then_settles():
    """Figs. 60-61, on the test leg: the piston runs towards the ground at up to ~300 mm/s."""
    r = E.leg_in_air(P)
    limit = TEST_LEG['leg_control.pi_integral_limit']
    u_max = limit + TEST_LEG['leg_control.pi_p_gain'] * 3300.0
    assert r['u'].max() <= u_max + 0.01                 # integral clamped
    assert r['max_speed'] == pytest.approx(0.30, rel=0.2)
    assert r['contact_time'] < 1.0
    tail = r['t'] > r['t'][-1] - 0.5
    assert r['true'][tail] == pytest.approx(3300.0, rel=0.1)
    assert np.ptp(r['true'][tail]) < 100.0              # settled


def test_the_four_controllers_compare_as_in_5_3_5():
    table = E.compare_controllers(P)
    assert table['pi']['index'] < table['fuzzy']['index']        # PI chosen: smallest error index
    assert table['compliance']['oscillation'] > 10 * table['pi']['oscillation'] + 100  # unstable (Fig. 48)
    # the hybrid balances force and position errors instead of following the force (5.3.4, Fig. 59)
    step = E.fig65_step(P, 'hybrid', 1000.0, 3000.0, feedforward=False)
    pi = E.fig65_step(P, 'pi', 1000.0, 3000.0, feedforward=False)
    tail = step['servo_t'] > step['servo_t'][-1] - 0.5
    hybrid_error = np.mean(step['servo_est'][tail] - 3000.0)
    assert abs(hybrid_error) > 3 * abs(np.mean(pi['servo_est'][tail] - 3000.0)) + 50.0


def test_blocked_port_swings_within_150_mV():
    """The underlap's calibration: a blocked port swings 0 -> supply "within three per cent of the
    control voltage (150 mV)" (1.2.2), on both actuators."""
    assert E.blocked_port_swing(P) == pytest.approx(0.150, rel=0.1)
    assert E.blocked_port_swing(TEST_LEG) == pytest.approx(0.150, rel=0.1)


def test_unloaded_vertical_piston_runs_about_300_mm_s_at_full_opening():
    assert E.unloaded_speed(P, 1) == pytest.approx(0.30, rel=0.15)   # 5.3.5


def test_open_loop_step_after_contact_is_a_slow_first_order_rise():
    """Fig. 44 (the test leg's hose compliance is calibrated on it): +30 mV after supporting contact
    gives a first-order-like rise of about 4 s, from a supporting foot."""
    r = E.fig44_open_loop(P)
    assert r['tau'] == pytest.approx(4.0, rel=0.1)
    assert 0.0 < r['step_from'] < r['step_to']


@pytest.mark.parametrize('sequence', ['FIG70_SEQUENCE', 'FIG71_SEQUENCE'])
def test_friction_feedforward_improves_figs_70_to_72(sequence):
    """Fig. 70 (1900 / 700 N) and Figs. 71-72 (small forces and changes): the compensation "greatly
    improved" the result (5.4.1); at least the 20 % of Figs. 67-68."""
    seq = getattr(E, sequence)
    off, on = (E.fig67_sequence(P, ff, sequence=seq)['mae'] for ff in (False, True))
    assert on <= 0.8 * off


def test_friction_feedforward_cuts_the_error_on_average_over_seeded_sequences():
    """Figs. 67-68 judged on 20 seeded sequences the Table 3 values were not identified on (tune_pi.py
    identifies them on single steps): the mean cut is the thesis's 20 % within two standard errors
    of the mean (our spread over sequences: std ~19 %)."""
    cuts = E.feedforward_over_sequences(P, range(20), {'ours': {}})['ours']
    assert cuts.mean() >= 0.20 - 2 * cuts.std() / np.sqrt(len(cuts))


def test_figs_45_46_excitation_drives_the_blocked_test_leg_to_its_ceiling():
    """Why Figs. 45-46 cannot be compared at the thesis's voltages (docs/HYDRAULICS.md): at 0.5 Hz the
    400 +- 200 mV lies beyond the valve's 150 mV swing, so the blocked test leg's estimate sits at its
    ceiling (supply x carrying area)."""
    ceiling = TEST_LEG['hydraulics.supply_pressure'] * TEST_LEG['hydraulics.area_a'][1]
    slow = E.fig45_sine(P, 0.5)
    assert min(slow['estimate_range']) > 0.99 * ceiling


def test_figs_45_46_the_stick_slip_puts_the_ankle_behind_the_estimate():
    """Inside the valve's swing (0.5 Hz, +- 50 mV about the voltage that supports 2 000 N) the
    250 N stiction holds the ankle while the estimate swings +- ~220 N: the ankle swings less and
    lags far behind (the thesis: ~90 deg). Without the stick-slip the ankle follows the estimate."""
    kw = dict(bias=None, amplitude=0.05, start_force=2000.0, cycles=6)
    held = E.fig45_sine(P, 0.5, **kw)
    free = E.fig45_sine(P, 0.5, friction=False, **kw)
    assert held['amplitude_true'] < 0.5 * held['amplitude_estimate']
    assert held['lag_deg'] > 45.0
    assert free['amplitude_true'] == pytest.approx(free['amplitude_estimate'], rel=0.05)
    assert abs(free['lag_deg']) < 5.0


def test_the_predictor_keeps_the_delayed_force_loop_from_ringing():
    # 20 ms on each leg-side hop (sensors -> leg, leg -> valve): the PI alone limit-cycles behind
    # the leg spring; with the predictor the ankle settles there (after an overshoot: the rate
    # under-predicts so stiff a support), and behind a five times softer support the large step
    # rings less than without it (at half a blocked actuator's rate, 7e4 N/(V s) vertical, it
    # over-predicts the soft support and rings more: scripts/leg_delay_bench.py)
    alone = E.delayed_step(P, 0.02, predictor=False)
    predicted = E.delayed_step(P, 0.02, predictor=True)
    undelayed = E.delayed_step(P, 0.0)
    assert alone['peak_to_peak'] > 1000.0
    assert predicted['peak_to_peak'] < 20.0 and predicted['step']['reach'] < 2.5 * undelayed['step']['reach']
    soft = P['hydraulics.leg_stiffness'][1] / 5.0
    soft_alone, soft_predicted = (E.delayed_step(P, 0.02, predictor=on, ref_from=1000.0, ref_to=6000.0,
                                                 stiffness=soft) for on in (False, True))
    assert soft_predicted['peak_to_peak'] < 0.5 * soft_alone['peak_to_peak']
    assert soft_predicted['step']['overshoot'] < 0.06

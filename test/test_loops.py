"""The posture loops: margins of a known loop, the identification's bookkeeping, and the standing
machine still on six and on four legs."""
import math

import numpy as np
import pytest

from mecant_body_ctrl.controller import velocity_loop_delay
from mecant_bringup import loops as L
from mecant_bringup.offline import OfflineMachine
from mecant_config import params as P
from mecant_config.timing import delays


def test_margins_of_an_integrator_with_a_delay():
    """L = K e^{-sT} / s: crossover at K rad/s, PM = 90 deg - K T, phase -180 deg at pi / (2 T)."""
    k, delay = 2.0 * math.pi * 1.0, 0.05
    f = np.geomspace(0.1, 20.0, 400)
    s = 2j * math.pi * f
    m = L.margins(f, k * np.exp(-s * delay) / s)
    assert m['crossover'] == pytest.approx(1.0, rel=0.01)
    assert m['phase_margin'] == pytest.approx(90.0 - math.degrees(k * delay), abs=0.5)
    w180 = math.pi / (2 * delay)
    assert m['phase_crossover'] == pytest.approx(w180 / (2 * math.pi), rel=0.01)
    assert m['gain_margin'] == pytest.approx(20 * math.log10(w180 / k), abs=0.1)


def test_a_resonance_past_minus_360_degrees_is_as_far_from_minus_one_as_its_wrapped_phase():
    """L = K e^{-sT} / s times a light resonance at 6.5 Hz that lifts |L| over 1 again, long after
    the phase passed -180 deg with |L| < 1 (as the legs' oil mode in the roll loop): the phase
    margin at that last crossover is the phase's distance above -540 deg, the gain margin the first
    phase crossover's. Where the phase passed -180 deg with |L| > 1, the margin stays negative."""
    def loop(f, k, delay, zeta=0.02, fn=6.5):
        s, wn = 2j * math.pi * f, 2.0 * math.pi * fn
        return k * np.exp(-s * delay) / s * wn ** 2 / (s ** 2 + 2.0 * zeta * wn * s + wn ** 2)
    f = np.geomspace(0.1, 20.0, 4000)
    m = L.margins(f, loop(f, math.pi, 0.1))
    mag = np.abs(loop(f, math.pi, 0.1))
    last = np.nonzero((mag[:-1] >= 1.0) & (mag[1:] < 1.0))[0][-1]
    assert f[last] > 6.5 and m['crossover'] == pytest.approx(f[last], rel=0.01)
    phase = np.degrees(np.unwrap(np.angle(loop(f, math.pi, 0.1))))
    assert -540.0 < phase[last] < -360.0
    assert m['phase_margin'] == pytest.approx(phase[last] + 540.0, abs=1.0)
    first = np.nonzero(phase < -180.0)[0][0]                      # about 1 / (4 T) = 2.5 Hz
    assert m['phase_crossover'] == pytest.approx(f[first], rel=0.01)
    assert m['gain_margin'] == pytest.approx(-20.0 * math.log10(mag[first]), abs=0.1)
    unstable = L.margins(f, loop(f, 10.0 * math.pi, 0.2, zeta=0.5))
    assert unstable['phase_margin'] < 0.0


def test_the_loop_as_it_runs_is_its_stiffness_and_damping_on_the_identified_plant():
    """Standing on six legs the rules stay in their dead zone: the loop gain measured from the
    feedback equals K P_y + D P_rate computed from the plant's responses. (Half the identification's
    pitch excitation: its full 800 N m takes the pitch out of the rules' 0.5 deg dead zone at 0.8 Hz.)"""
    p = P.load()
    r = L.identify(p, 'pitch', freqs=(0.8, 2.0, 4.0), amplitude=0.5 * L.AMPLITUDE['pitch'])
    k, d = p['body_control.attitude_stiffness'][1], p['body_control.attitude_damping'][1]
    assert np.allclose(L.linear_loop(r, k, d), r.loop, rtol=0.02)
    assert np.all(np.abs(r.p_y) > 0) and np.all(np.diff(np.abs(r.p_y)) < 0)      # falls with frequency


def altitude_spread(overrides: dict, lifted=(), seconds=3.0, scenario='flat', lift_at=1.0, after=2.0) -> float:
    """Peak-to-peak [m] of the truth altitude of the standing machine over ``seconds``, ``after`` [s]
    after the legs ``lifted`` were asked up at ``lift_at`` [s]."""
    m = OfflineMachine(P.load(overrides=overrides), scenario)
    z = []
    try:
        m.run(lift_at)
        if lifted:
            m.body.lift_legs(list(lifted))
        m.run(after)
        m.run(seconds, lambda t: z.append(m.sim.truth().altitude))
    finally:
        m.close()
    return float(np.ptp(z))


DELAYED = delays(0.02)


@pytest.mark.parametrize('lifted, limit, delays', [((), 0.002, {}), ((3, 4), 0.005, {}), ((), 0.002, DELAYED),
                                                  ((3, 4), 0.005, DELAYED)],
                         ids=['six legs', 'four legs', 'six legs, 20 ms per hop', 'four legs, 20 ms per hop'])
def test_standing_still_the_body_stays_within_its_band(lifted, limit, delays):
    # at 20 ms per hop the legs' force loops stand on their dead-time predictor (26 mm without it)
    assert altitude_spread(delays, lifted) <= limit


def test_four_legs_on_a_fork_stand_still_one_second_after_the_support_changed():
    """support_release's stance: legs 3 and 6 asked up at 0.3 s, before the machine has settled
    (they leave the support at about 0.6 s), leg 2 on the fork: 0.5 mm (docs/CLOSED_LOOP.md)."""
    assert altitude_spread({}, (3, 6), seconds=2.0, scenario='forklift', lift_at=0.3, after=1.3) <= 0.005


@pytest.mark.parametrize('axis, lifted', [('altitude', ()), ('pitch', ()), ('altitude', (3, 4))],
                         ids=['altitude, six legs', 'pitch, six legs', 'altitude, four legs'])
def test_the_altitude_and_pitch_loops_have_their_margins(axis, lifted):
    """The goal of >= 45 deg and >= 6 dB, as the loops run, around their crossovers. On four legs
    the rules' forces are what the phase margin hangs on (in proportion to the legs, 667 N, it is 41 deg)."""
    r = L.identify(P.load(), axis, legs_lifted=lifted, freqs=(0.45, 0.6, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.2, 4.0))
    m = L.margins(r.f, r.loop)
    assert m['phase_margin'] >= 45.0 and m['gain_margin'] >= 6.0, m


def test_on_four_legs_the_roll_s_own_pair_keeps_its_margins_behind_20_ms_per_hop():
    """The four-leg roll loop at 20 ms per hop, as it runs, around its phase crossover (3.2 Hz) and
    the oil mode's crossover (5 Hz): >= 45 deg and >= 6 dB; the five- and six-leg pair (stiffer) on
    the same plant has less than 6 dB (4.6 dB on its own plant, docs/CLOSED_LOOP.md)."""
    p = P.load(overrides=DELAYED)
    r = L.identify(p, 'roll', legs_lifted=(3, 4), freqs=(2.0, 2.5, 3.2, 4.0, 5.0, 6.3))
    m = L.margins(r.f, r.loop)
    assert m['phase_margin'] >= 45.0 and m['gain_margin'] >= 6.0, m
    k, d = p['body_control.attitude_stiffness'][0], p['body_control.attitude_damping'][0]
    one_pair = L.margins(r.f, L.linear_loop(r, k, d))
    assert one_pair['gain_margin'] < 6.0, one_pair


def test_the_velocity_loop_is_the_body_mass_behind_its_p_term():
    """Motion mode at a standstill: the feedback is the P term on the odometry's velocity, and at
    low frequency the plant from the x force to that velocity is the body's mass, 1 / (M w), its
    integral the distance travelled."""
    p = P.load()
    r = L.identify(p, 'velocity', freqs=(0.45, 0.6))
    assert np.allclose(L.linear_loop(r, 0.0, p['body_control.velocity_gain']), r.loop, rtol=0.02)
    w = 2.0 * math.pi * r.f
    mass = p['machine.mass'] * w * np.abs(r.p_rate)
    assert np.all((0.6 < mass) & (mass < 1.3)), mass
    assert np.allclose(r.p_y * 1j * w, r.p_rate, rtol=0.1)      # a sum over body cycles: half a cycle ahead


def test_behind_20_ms_per_hop_the_velocity_predictor_keeps_the_loop_s_margins():
    """At 20 ms on every hop, with ``body_control.velocity_predictor``, the P term closes on the
    velocity plus what its forces of the round trip add (80 ms, F dt / M): the loop as it runs is the
    P term through :func:`loops.smith_rate` on the identified plant, with >= 45 deg and >= 6 dB;
    without the predictor the same plant has less than 40 deg and 6 dB (PM 37 deg, GM 5 dB)."""
    p = P.load(overrides={**DELAYED, 'body_control.velocity_predictor': True})
    freqs = (0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.6)
    r = L.identify(p, 'velocity', freqs=freqs)
    gain, delay = p['body_control.velocity_gain'], velocity_loop_delay(p)
    assert delay == pytest.approx(0.08)
    smith = L.smith_rate(r.f, gain, p['machine.mass'], delay)
    assert np.allclose(L.linear_loop(r, 0.0, gain, smith), r.loop, rtol=0.1)
    m = L.margins(r.f, r.loop)
    assert m['phase_margin'] >= 45.0 and m['gain_margin'] >= 6.0, m
    bare = L.margins(r.f, L.linear_loop(r, 0.0, gain))
    assert bare['phase_margin'] < 40.0 and bare['gain_margin'] < 6.0, bare

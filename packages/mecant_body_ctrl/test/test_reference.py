"""Wrench reference pieces (4.1, 4.2), feasibility handling (4.3) and the controller cycle."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from mecant_body_ctrl import feasibility as FZ
from mecant_body_ctrl import reference as R
from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_config import kinematics as K
from mecant_config import params
from mecant_leg_ctrl.force_control import DeadTimePredictor


def test_gravity_wrench_level_and_tilted():
    w = R.gravity_wrench(R.gravity_direction(0, 0), 1223.0, 9.81, [0.1, 0, 0])
    assert_allclose(w[:3], [0, 0, 1223 * 9.81])
    assert_allclose(w[3:], np.cross([0.1, 0, 0], w[:3]))          # r x F (Eq. 14)
    w = R.gravity_wrench(R.gravity_direction(0, np.radians(8.6)), 1223.0, 9.81, [0, 0, 0])
    assert w[0] == pytest.approx(-0.15 * 12000, rel=0.01)            # List 1: the slope of 8.6 deg


def test_operator_reference_accelerates_then_settles():
    op = R.OperatorReference(1223.0, [255, 824, 1028], alpha=1.0)
    w = op.update([0.1, 0, 0], [0, 0, 0], [0, 0, 0], 0.033)
    assert w[0] == pytest.approx(1223 * 0.1 / 0.033)
    w = op.update([0.1, 0, 0.0], [0, 0, 0.2], [0, 0, 0.2], 0.033)
    assert w[0] == pytest.approx(0.0, abs=1e-9)
    assert w[1] == pytest.approx(1223 * 0.1 * 0.2)                 # centripetal (Eq. 15)
    assert w[5] == pytest.approx(1028 * 0.2 / 0.033)               # Euler (Eq. 20)


def test_velocity_feedback_integral_carries_a_constant_loss_that_p_alone_falls_behind_on():
    p = params.load()
    mass, dt, loss, v_ref = p['machine.mass'], p['body_control.period'], 80.0, np.array([0.1, 0.0, 0.0])

    def final_speed(integral_gain):
        fb, v = R.VelocityFeedback(p['body_control.velocity_gain'], integral_gain, 1000.0), 0.0
        for _ in range(int(20.0 / dt)):        # a point body with a constant loss along x
            v += dt * (fb.update(v_ref, [v, 0.0], dt)[0] - loss) / mass
        return v, fb
    v_p, _ = final_speed(0.0)
    assert v_p == pytest.approx(0.1 - loss / p['body_control.velocity_gain'], rel=1e-3)
    v_pi, fb = final_speed(p['body_control.velocity_integral_gain'])
    assert v_pi == pytest.approx(0.1, abs=1e-4) and fb.integral[0] == pytest.approx(loss, rel=1e-2)
    fb.update(np.zeros(3), [0.1, 0.0], dt)         # at rest there is nothing to carry
    assert fb.integral.tolist() == [0.0, 0.0]
    assert fb.update(v_ref, [0.05, 0.0], dt, integrate=False)[0] == pytest.approx(0.05 * fb.gain)
    clamp = R.VelocityFeedback(0.0, 1e5, 300.0)
    for _ in range(100):
        out = clamp.update(v_ref, [0.0, 0.0], dt)
    assert out.tolist() == [300.0, 0.0]


def test_the_velocity_predictor_keeps_a_delayed_mass_loop_from_ringing():
    """A point body behind 80 ms of transport (20 ms per hop), P alone: the step's overshoot."""
    p = params.load()
    mass, dt, gain, delay = p['machine.mass'], p['body_control.period'], p['body_control.velocity_gain'], 0.08
    lag = round(delay / 0.001)

    def overshoot(predict: bool) -> float:
        fb = R.VelocityFeedback(gain, 0.0, 0.0, DeadTimePredictor(np.full(2, 1.0 / mass), delay, dt) if predict else None)
        v, force, seen, speeds = 0.0, [0.0] * lag, [0.0] * lag, []
        for k in range(int(6.0 / 0.001)):            # 1 kHz plant; the controller every body period
            if k % round(dt / 0.001) == 0:
                f = fb.update([0.1, 0.0, 0.0], [seen[-lag], 0.0], dt, integrate=False)[0]
            force.append(f)
            v += 0.001 * force[-lag] / mass
            seen.append(v)
            speeds.append(v)
        return max(speeds) / 0.1 - 1.0
    assert overshoot(True) < 0.15 < 0.3 < overshoot(False)          # 8 % and 36 %
    still = R.VelocityFeedback(6000.0, 0.0, 0.0)
    assert still.update([0.1, 0.0, 0.0], [0.04, 0.0], dt)[0] == 6000.0 * 0.06     # no delay: as it was


def test_utility_force_path_frame_torque_and_deadman_ramp():
    u = R.UtilityForce(500.0, 4000.0, [1.3, 0, 0], ramp=0.2)
    w = u.update(1.0, 0.0, True, 0.0, 0.0, 0.033)
    assert_allclose(w[:3], [4000, 0, 500])
    assert_allclose(w[3:], np.cross([1.3, 0, 0], [4000, 0, 500]))
    t, f = 0.0, w
    while np.linalg.norm(f[:3]) > 1e-9:
        f = u.update(0.0, 0.0, False, 0.0, 0.0, 0.033)
        t += 0.033
    assert t <= 0.2 + 0.033
    with pytest.raises(ValueError, match='u_x=1.5'):
        u.update(1.5, 0.0, True, 0.0, 0.0, 0.033)


def test_hybrid_median_rejects_spikes():
    f = R.HybridMedianFilter()
    out = [f(x) for x in [0.0] * 9 + [0.2] + [0.0] * 9]
    assert max(out) < 0.06


def rule(**kw):
    p = params.load()
    r = R.RuleParams.from_list(p['body_control.rules_attitude_6'])
    for k, v in kw.items():
        setattr(r, k, v)
    return r


def test_rule_controller_corrects_and_brakes():
    c = R.RuleController(rule(saturation_slope=0.0))
    assert c.step(0.05, 0.0) == pytest.approx(c.p.accel_pos)        # error beyond dead zone: accelerate
    assert c.state == R.ACCELERATING
    assert c.step(0.01, 0.1) < 0 and c.state == R.BRAKING            # near, fast: brake
    assert c.step(0.012, -0.01) == 0.0 and c.state == R.IDLE         # speed reversed: stop braking


def test_rule_controller_does_not_chatter_on_the_dead_zone_edge():
    c = R.RuleController(rule())
    edge = c.p.dead_zone
    active = []
    for k in range(40):
        c.step(edge * (1.02 if k % 2 else 0.98), 0.0)
        active.append(c.state != R.IDLE)
    switches = sum(a != b for a, b in zip(active, active[1:]))
    assert switches <= 3       # a naive dead-zone switch toggles 39 times
    rng = np.random.default_rng(0)
    c.reset()
    active = []
    for _ in range(100):
        c.step(edge * (1.0 + 0.03 * rng.standard_normal()), 0.0)
        active.append(c.state != R.IDLE)
    switches = sum(a != b for a, b in zip(active, active[1:]))
    assert switches <= 10      # noise around the edge: naive switching toggles ~50 times


def test_stability_margin_and_centre():
    sq = np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0.0]])
    assert FZ.stability_margin(sq, (0, 0)) == pytest.approx(1.0)
    assert FZ.stability_margin(sq, (1.5, 0)) == pytest.approx(-0.5)
    assert_allclose(FZ.support_centre(sq), [0, 0], atol=1e-12)


def nominal_legs(p, t=0.0):
    feet = np.asarray(p['machine.nominal_feet']).reshape(6, 3)
    hips = np.asarray(p['machine.hip_positions']).reshape(6, 3)
    geo = K.LegGeometry.from_params(p)
    return {i + 1: LegInput(feet[i], K.inverse(feet[i] - hips[i], geo), t) for i in range(6)}


@pytest.mark.parametrize('method', ['pseudoinverse', 'two_phase', 'qp'])
def test_controller_carries_the_weight_and_drops_stale_legs(method):
    p = params.load()
    bc = BodyController(p)
    bc.set_method(method)
    legs = nominal_legs(p)
    out = bc.step(0.02, legs, 0.0, 0.0, [0, 0, 0], Operator())
    assert out.support == [1, 2, 3, 4, 5, 6]
    assert sum(f[2] for f in out.forces.values()) == pytest.approx(1223 * 9.81, rel=1e-3)
    legs[3].stamp = -1.0                                             # leg 3 silent for a second
    out = bc.step(0.05, legs, 0.0, 0.0, [0, 0, 0], Operator())
    assert 3 not in out.support and len(out.forces) == 5
    assert sum(f[2] for f in out.forces.values()) == pytest.approx(1223 * 9.81, rel=1e-3)


def test_controller_rejects_bad_inputs():
    p = params.load()
    bc = BodyController(p)
    with pytest.raises(ValueError, match='roll nan'):
        bc.step(0.0, nominal_legs(p), float('nan'), 0.0, [0, 0, 0], Operator())
    with pytest.raises(ValueError, match='altitude reference 3.0'):
        bc.set_altitude(3.0)
    with pytest.raises(ValueError, match="unknown distribution method 'magic'"):
        bc.set_method('magic')


def test_controller_holds_instead_of_commanding_upward_forces():
    p = params.load()
    bc = BodyController(p)
    legs = nominal_legs(p)
    first = bc.step(0.02, legs, 0.0, 0.0, [0, 0, 0], Operator())
    for i in (1, 3, 5):                      # only the right-hand legs left: cg outside the support
        legs[i].fault = 1
    out = bc.step(0.05, legs, 0.0, 0.0, [0, 0, 0], Operator())
    assert out.held and out.feasibility.change_support_set
    assert all(np.allclose(out.forces[i], first.forces[i]) for i in out.forces)

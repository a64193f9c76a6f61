"""Gaits (6.1, 4.4): duty times, step order, swing trajectories, support-set checks."""
import math

import numpy as np
import pytest

from mecant_body_ctrl import gait as G
from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_body_ctrl.schemes import leg_commands
from mecant_body_ctrl.support import Support
from mecant_body_ctrl.walking import SHIFT_SPEED, Walking
from mecant_leg_ctrl.leg import MODE_DECOMPOSED, MODE_SUPPORT
from mecant_config import params

P = params.load()
CENTRES = np.asarray(P['machine.nominal_feet']).reshape(6, 3)
HIPS = np.asarray(P['machine.hip_positions']).reshape(6, 3)


def walk(gait, t, feet, contact, velocity, yaw_rate, moving, can_lift, **kw):
    """One gait update with the test's positional shorthand."""
    return gait.update(t, feet, contact, velocity=velocity, yaw_rate=yaw_rate, moving=moving, can_lift=can_lift, **kw)


def gait(kind='free', **kw):
    p = G.GaitParams.from_params(P)
    p.kind = kind
    for k, v in kw.items():
        setattr(p, k, v)
    return G.Gait(p, CENTRES)


def test_duty_time_is_the_time_to_the_cwv_boundary():
    assert G.duty_time([0.1, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == pytest.approx(3.0)   # 0.3 m at 0.1 m/s
    assert G.duty_time([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], 0.2) == math.inf
    assert G.duty_time([-0.3, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == 0.0               # outside, leaving
    assert G.duty_time([0.3, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == pytest.approx(5.0)  # ahead: crosses it


def test_free_gait_lifts_the_leg_closest_to_its_boundary_first():
    g = gait(duty_horizon=5.0)
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    feet[4][0] -= 0.15                  # leg 4 has walked back nearly to its boundary
    contact = {i: True for i in feet}
    targets = walk(g, 0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert list(targets)[0] == 4
    assert not set(targets) & set(G.NEIGHBOURS[4])          # no neighbour of a swinging leg lifts


def test_free_gait_honours_the_support_check_and_standing_still():
    g = gait(duty_horizon=5.0)
    feet = {i: CENTRES[i - 1] - [0.15, 0, 0] for i in range(1, 7)}
    contact = {i: True for i in feet}
    assert walk(g, 0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: False) == {}
    assert walk(g, 0.0, feet, contact, np.zeros(3), 0.0, False, lambda legs: True) == {}


def test_tripod_alternates_its_two_groups():
    g = gait('tripod')
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    contact = {i: True for i in feet}
    first = walk(g, 0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert sorted(first) == [1, 4, 5]
    assert walk(g, 0.5, feet, {**contact, 1: False, 4: False, 5: False}, np.array([0.1, 0, 0]), 0.0, True,
                    lambda legs: True).keys() == first.keys()      # one group at a time
    second = walk(g, 1.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert sorted(second) == [2, 3, 6]                             # group 1 landed (contact after lift-off)


def test_swing_lifts_transfers_places_and_then_searches_down():
    p = G.GaitParams.from_params(P)
    s = G.Swing(0.0, np.array([0.0, 1.2, -0.61]), np.array([0.14, 1.2, -0.61]))
    top = s.target(0.5 * p.swing_time, p)
    assert top[2] == pytest.approx(-0.61 + p.step_height)
    assert s.target(0.0, p)[:2] == pytest.approx([0.0, 1.2])
    assert s.target(p.swing_time, p) == pytest.approx([0.14, 1.2, -0.61])
    lagging = np.array([0.14, 1.2, -0.61 + 2 * G.ARRIVED])      # the leg's rate-limited loop lags placing
    s.follow(p.swing_time, lagging, p)
    assert s.target(p.swing_time + 0.1, p)[2] == pytest.approx(-0.61)   # waits for the foot above the ground
    s.follow(p.swing_time + 0.1, s.target(p.swing_time + 0.1, p), p)    # ... which has come down
    later = s.target(p.swing_time + 1.1, p)
    assert later[2] == pytest.approx(-0.61 - min(p.search_depth, p.search_speed))   # the horse feels for the ground


def test_a_foot_that_never_comes_down_starts_its_search_all_the_same():
    p = G.GaitParams.from_params(P)
    s = G.Swing(0.0, np.array([0.0, 1.2, -0.61]), np.array([0.14, 1.2, -0.61]))
    stuck = np.array([0.14, 1.2, -0.3])
    for t in np.arange(p.swing_time, (1.0 + G.SETTLE) * p.swing_time + 0.05, 0.04):
        s.follow(t, stuck, p)
    assert s.search_from == pytest.approx((1.0 + G.SETTLE) * p.swing_time, abs=0.05)


def legs_at(centres, t=0.0):
    return {i: LegInput(centres[i - 1].copy(), np.array([0.3, 0.3, 0.0]), t) for i in range(1, 7)}


def test_lift_legs_refuses_unknown_ids_and_unstable_supports():
    c = BodyController(P)
    feet = {i: CENTRES[i - 1] for i in range(1, 7)}
    with pytest.raises(ValueError, match='unknown leg id 7'):
        c.lift_legs([7], feet)
    with pytest.raises(ValueError, match='at least 3'):
        c.lift_legs([1, 2, 3, 4], feet)
    with pytest.raises(ValueError, match='stability margin'):
        c.lift_legs([3, 4, 5], feet)                 # legs 1, 2, 6: the centre of gravity is outside
    assert 'supporting' in c.lift_legs([3, 6], feet)


def test_a_lifted_leg_is_unloaded_over_the_ramp_and_the_forces_keep_the_weight():
    c = BodyController(P)
    ramp = P['body_control.support_ramp_time']
    t, fz = 0.0, []
    c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), Operator())
    c.lift_legs([3, 6], {i: CENTRES[i - 1] for i in range(1, 7)})
    while t < ramp + 0.2:
        t += 0.033
        out = c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), Operator())
        fz.append(out.forces.get(3, np.zeros(3))[2])
        total = sum(f[2] for f in out.forces.values())
        assert total == pytest.approx(out.wrench[2], rel=1e-6)     # the blend keeps the wrench
    assert fz[0] > 1000.0 and fz[-1] == 0.0                        # 3 leaves the support after the ramp
    assert all(b <= a + 1e-6 for a, b in zip(fz, fz[1:]))           # ... decreasing on the way
    assert set(out.swing) == {3, 6}


def test_a_leg_being_unloaded_sheds_its_thrust_before_its_weight():
    """A utility push (1 kN forward) while legs 3 and 6 are unloaded: their horizontal order goes as
    w**2, their vertical as w (4.4's ramp), so their tangential/normal ratio falls with w; the
    six components still sum to the wrench (feet at one height)."""
    c = BodyController(P)
    c.set_mode('utility')
    ramp, t = P['body_control.support_ramp_time'], 0.0
    push = Operator(utility=(0.25, 0.0), deadman=True)
    for _ in range(30):                                          # the push built up on six legs
        t += 0.033
        out = c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), push)
    c.lift_legs([3, 6], {i: CENTRES[i - 1] for i in range(1, 7)})
    ratios = []
    while t < 30 * 0.033 + ramp - 0.033:
        t += 0.033
        out = c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), push)
        f = out.forces[3]
        ratios.append((c.support.weight(t, 3), math.hypot(f[0], f[1]) / f[2]))
        feet = np.array([CENTRES[i - 1] for i in out.forces])
        forces = np.array(list(out.forces.values()))
        np.testing.assert_allclose(np.r_[forces.sum(0), np.cross(feet, forces).sum(0)], out.wrench, atol=1e-2)
    assert out.wrench[0] > 500.0
    (w0, r0), (w1, r1) = ratios[0], ratios[-1]
    assert w1 < 0.3 and r0 > 0.05
    assert r1 == pytest.approx(r0 * w1 / w0, rel=0.25)           # ratio ~ w: the thrust went first


@pytest.mark.parametrize('carried', [0.0, 900.0])
def test_a_landed_leg_is_loaded_from_the_force_it_already_carries(carried):
    """4.4's loading ramp starts where the touch-down left the foot: a foot whose normal force
    were taken off again while its tangential force lags would slip."""
    c = BodyController(P)
    t = 0.0
    c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), Operator())
    while t < 1.0:                                   # leg 3 off the ground for longer than a ramp
        t += 0.033
        legs = legs_at(CENTRES, t)
        legs[3].contact = False
        c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
    t += 0.033
    legs = legs_at(CENTRES, t)
    legs[3].force = np.array([0.0, 0.0, carried])
    out = c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
    assert out.forces[3][2] == pytest.approx(carried, abs=1.0)
    assert sum(f[2] for f in out.forces.values()) == pytest.approx(out.wrench[2], rel=1e-6)


@pytest.mark.parametrize('landing_force', [200.0, 2500.0])
def test_a_decomposed_leg_is_loaded_without_horizontal_force_and_held_where_its_foot_came_to_rest(landing_force):
    """Decomposed (6.2) with 4.4's loading ramp: the landed leg sheds its thrust while its normal
    force builds (no position loop bracing a foot the soil does not yet hold), then holds its
    foot's place. A leg that lands carrying its whole share already (its ramp starts at the end,
    ``_start_loading``) is still held under force control for a ramp time."""
    c = BodyController({**P, 'body_control.leg_mode': 'decomposed'})
    ramp, t = P['body_control.support_ramp_time'], 0.0
    legs = legs_at(CENTRES, t)
    c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
    while t < 1.0:                                   # leg 3 off the ground for longer than a ramp
        t += 0.033
        legs = legs_at(CENTRES, t)
        legs[3].contact = False
        c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
    landed = t
    foot = CENTRES[2].copy()
    while t < landed + 0.8 * ramp:                   # landed, still moving: the ramp follows it
        t += 0.033
        foot += [0.003, 0.0, 0.0]
        legs = legs_at(CENTRES, t)
        legs[3] = LegInput(foot.copy(), np.array([0.3, 0.3, 0.0]), t, force=np.array([150.0, -80.0, landing_force]))
        out = c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
        mode, force, _, _ = leg_commands(out, c.leg_mode, 500.0)[3]
        assert mode == MODE_SUPPORT and force[:2] == pytest.approx([0.0, 0.0]) and force[2] > 0.0
        assert leg_commands(out, c.leg_mode, 500.0)[1][0] == MODE_DECOMPOSED
    while t < landed + 1.5 * ramp:
        t += 0.033
        legs = legs_at(CENTRES, t)
        legs[3] = LegInput(foot.copy(), np.array([0.3, 0.3, 0.0]), t)
        out = c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
    mode, force, place, _ = leg_commands(out, c.leg_mode, 500.0)[3]
    assert mode == MODE_DECOMPOSED                   # where the foot came to rest, 24 mm from where it landed
    assert np.linalg.norm(place[:2] - foot[:2]) < 5e-3 < np.linalg.norm(place[:2] - CENTRES[2][:2]) - 0.015


def test_tetrapod_steps_in_its_three_pairs():
    g = gait('tetrapod')
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    contact = {i: True for i in feet}
    order = []
    for k in range(3):
        order.append(sorted(walk(g, float(k), feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)))
        walk(g, k + 0.5, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: False)   # the pair lands
    assert order == [[3, 6], [1, 4], [2, 5]]


def test_a_swing_starts_when_its_leg_no_longer_carries_from_where_the_foot_is():
    g = gait(duty_horizon=5.0)
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    feet[4][0] -= 0.15
    contact = {i: True for i in feet}
    v = np.array([0.1, 0, 0])
    walk(g, 0.0, feet, contact, v, 0.0, True, lambda legs: legs == [4], unload_time=0.3)
    assert g.swings[4].t0 == pytest.approx(0.3)
    feet[4] = feet[4] - [0.05, 0, 0]            # the body walked on while leg 4 was still carrying
    walk(g, 0.5, feet, contact, v, 0.0, True, lambda legs: False, unload_time=0.3, carrying={1, 2, 3, 4, 5, 6})
    assert g.swings[4].t0 == pytest.approx(0.5)                 # its unloading started over: later lift-off
    assert g.swings[4].start == pytest.approx(feet[4])          # ... from where the foot is now
    g.cancel(0.6, 4)                                            # called off: supports again, loads first
    assert 4 not in g.swings
    assert walk(g, 0.7, feet, contact, v, 0.0, True, lambda legs: True, unload_time=0.3).keys().isdisjoint({4})


def test_a_foot_near_the_ground_moves_with_it():
    p = G.GaitParams.from_params(P)
    ground = np.array([-0.1, 0.0])
    s = G.Swing(0.0, np.array([0.0, 1.2, -0.61]), np.array([0.14, 1.2, -0.61]), ground_velocity=ground)
    early = s.target(0.1 * p.swing_time, p)                 # unloading and lifting off: no drag
    assert early[:2] == pytest.approx([-0.1 * 0.1 * p.swing_time, 1.2])
    assert early[2] > -0.61
    late = s.target(p.swing_time, p)                        # set down moving with the ground
    assert late[0] == pytest.approx(0.14 - 0.1 * (1.0 - G.SHIFT[1]) * p.swing_time)


def test_a_step_the_others_cannot_carry_is_called_off_and_the_leg_loaded_back():
    c = BodyController(P)
    c.set_mode('walk')
    forward = Operator(velocity=np.array([0.1, 0.0, 0.0]), deadman=True)
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    feet[1][0] -= 0.2                      # leg 1 nearest its boundary: the free gait steps it first
    feet[2][0] -= 0.1                      # legs 2, 5 and 6 leave the centre of gravity outside their triangle
    t, out = 0.0, None
    while out is None or out.forces[1][2] > 0.9 * out.forces[2][2]:
        out = c.step(t, {i: LegInput(f.copy(), np.array([0.3, 0.3, 0.0]), t) for i, f in feet.items()},
                     0.0, 0.0, np.zeros(3), forward)
        t += 0.033
        assert t < 0.3, 'leg 1 was never unloaded'
    # Legs 3 and 4 lose the ground while leg 1 is being unloaded: 2, 5 and 6 cannot carry the body.
    for k in range(20):
        legs = {i: LegInput(f.copy(), np.array([0.3, 0.3, 0.0]), t) for i, f in feet.items()}
        for i in (3, 4):
            legs[i] = LegInput(feet[i] + [0, 0, 0.1], np.array([0.3, 0.3, 0.0]), t, contact=False)
        out = c.step(t, legs, 0.0, 0.0, np.zeros(3), forward)
        assert 1 in out.support and 1 not in out.swing, (k, out.forces)        # the step is called off ...
        assert sum(f[2] for f in out.forces.values()) == pytest.approx(out.wrench[2], rel=1e-6)
        t += 0.033
    assert out.forces[1][2] > 1000.0                         # ... and the leg loaded back


def test_a_step_the_others_cannot_yet_carry_waits_at_the_leg_s_share_then_is_called_off():
    """Legs 2-6 carry the weight without leg 1 but not with the attitude corrections: the step
    waits, leg 1's share held where it is, while the others carry what they can of the
    corrections; after gait.step_patience the step is called off. With no patience it
    is at once."""
    def walk(patience):
        c = BodyController({**P, 'gait.step_patience': patience})
        c.set_mode('walk')
        forward = Operator(velocity=np.array([0.1, 0.0, 0.0]), deadman=True)
        feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
        feet[1][0] -= 0.2                  # leg 1 nearest its boundary: the free gait steps it first
        feet[2][0] -= 0.09                 # the centre of gravity near the edge of legs 2, 5 and 6
        t, seen = 0.0, []
        while t < 2.0:
            out = c.step(t, {i: LegInput(f.copy(), np.array([0.3, 0.3, 0.0]), t) for i, f in feet.items()},
                         -0.03 if t > 0.1 else 0.0, 0.03 if t > 0.1 else 0.0, np.zeros(3), forward)
            waits = [m for m in out.messages if m.startswith('leg 1 waits to lift')]
            seen.append((t, 1 in c.support.lifted, c.support.weight(t, 1) if 1 in c.support.lifted else None, waits))
            t += 0.033
        return seen

    patience = 0.3
    seen = walk(patience)
    waiting = [k for k, (_, _, _, waits) in enumerate(seen) if waits]
    assert waiting, 'no step waited'
    first = waiting[0]
    run = [k for k in range(first, len(seen)) if seen[k][3]]
    run = run[:next((n for n in range(1, len(run)) if run[n] != run[n - 1] + 1), len(run))]
    weights = [seen[k][2] for k in run]
    assert max(weights) - min(weights) < 1e-9 and weights[0] > 0.5       # the share held, not shed
    assert (len(run) - 1) * 0.033 <= patience + 0.033
    after = seen[run[-1] + 1]
    assert not after[1] and not after[3]                                  # then called off: leg 1 supports
    assert not any(waits for _, _, _, waits in walk(0.0))


def test_decomposed_places_yield_to_the_force_the_legs_spend_against_each_other():
    c = BodyController({**P, 'body_control.leg_mode': 'decomposed'})
    push = np.array([300.0, 0.0, 2000.0])        # leg 1 pushes forward, the others hold it back
    back = np.array([-60.0, 0.0, 2000.0])
    t, before = 0.0, None
    for k in range(30):
        t = 0.033 * k
        legs = {i: LegInput(CENTRES[i - 1].copy(), np.array([0.3, 0.3, 0.0]), t,
                            force=push if i == 1 else back) for i in range(1, 7)}
        out = c.step(t, legs, 0.0, 0.0, np.zeros(3), Operator())
        before = out.positions[1].copy() if before is None else before
    moved = out.positions[1] - before
    # The ground pushes leg 1's foot forward harder than the mean: its place moves forward, so its
    # loop pushes the ground backward less; standing still, the others' places move back.
    assert moved[0] > 0.005 and abs(moved[1]) < 1e-6
    assert out.positions[2][0] < CENTRES[1][0]


def test_a_body_waiting_for_a_leg_that_cannot_step_moves_over_the_others():
    c = BodyController(P)
    feet = {i: CENTRES[i - 1] + [0.25, 0, 0] for i in range(1, 7)}   # 1-4, 6 stepped far ahead ...
    feet[5] = CENTRES[4] - [0.42, 0, 0]                                 # ... leg 5 is left at its reach
    legs = {i: LegInput(f, np.array([0.3, 0.3, 0.0]), 0.0) for i, f in feet.items()}
    assert not c.can_lift(legs, [5])                         # without 5 the cg is at the polygon's edge

    def plan(op):
        w = Walking(P, CENTRES, HIPS, P['machine.cg_offset'])
        w.plan(0.0, legs, op, support=Support(P), held=False, altitude_ref=P['machine.nominal_altitude'],
               can_lift=c.can_lift, body_motion=(np.zeros(3), 0.0))
        return w
    w = plan(Operator(velocity=np.array([0.1, 0.0, 0.0]), deadman=True))
    assert w.targets == {} and w.scale == 0.0                # leg 5 cannot step, the body cannot go on
    assert w.shift[0] > 0.02 and np.linalg.norm(w.shift) <= SHIFT_SPEED + 1e-9   # forward, over the legs that stay
    assert np.all(plan(Operator()).shift == 0.0)             # dead-man released: the body stays


def test_a_transfer_the_rotary_cannot_follow_gets_a_longer_swing():
    p = G.GaitParams.from_params(P)
    hips = np.asarray(P['machine.hip_positions']).reshape(6, 3)
    g = G.Gait(p, CENTRES, hips)
    h = hips[1]

    def foot(angle):     # 1.2 m from leg 2's hip, ``angle`` from straight out
        out = math.atan2(CENTRES[1, 1] - h[1], CENTRES[1, 0] - h[0]) + angle
        return h + np.array([1.2 * math.cos(out), 1.2 * math.sin(out), -0.6])

    assert g.swing_time(2, foot(-0.2), foot(0.2)) == pytest.approx(p.swing_time)     # a steady stride
    long = g.swing_time(2, foot(-0.5), foot(0.5))                                    # from a standing start
    assert long == pytest.approx(1.0 / p.transfer_turn_rate / (G.SHIFT[1] - G.SHIFT[0]))
    s = G.Swing(0.0, foot(-0.5), foot(0.5), duration=long)
    assert s.target(0.7 * long, p)[:2] == pytest.approx(foot(0.5)[:2])              # the transfer ends later
    assert not np.allclose(s.target(0.7 * p.swing_time, p)[:2], foot(0.5)[:2])
    assert G.Gait(p, CENTRES).swing_time(2, foot(-0.5), foot(0.5)) == p.swing_time   # no hips: no stretching

"""The leg servo: modes, bumpless transfer, contact, end of stroke, every bad-input case."""
import numpy as np
import pytest

from mecant_config import kinematics as K
from mecant_leg_ctrl import leg as L
from mecant_config import params

P = params.load()
DT = P['leg_control.servo_period']


def reading(t, joints=(0.15, 0.1, np.pi / 2), force=(0.0, 2000.0, 0.0), velocity=(0, 0, 0)):
    """Sensors of leg 1 holding actuator ``force`` (b-chambers at 5 MPa)."""
    area_a = np.array([*P['hydraulics.area_a'], P['hydraulics.rot_displacement']])
    area_b = np.array([*P['hydraulics.area_b'], P['hydraulics.rot_displacement']])
    pb = np.full(3, 5e6)
    pa = (np.asarray(force) + pb * area_b) / area_a
    return L.Reading(t, np.array(joints, float), np.array(velocity, float), pa, pb, 26.5e6)


def support(t, force=(0.0, 0.0, 2000.0), leg_id=1):
    return L.Command(t, leg_id, L.MODE_SUPPORT, np.array(force, float))


@pytest.fixture
def leg():
    return L.LegController(P, 1)


def test_mode_and_fault_numbers_match_the_messages():
    from mecant_msgs.msg import LegCommand, LegState
    assert (L.MODE_IDLE, L.MODE_SUPPORT, L.MODE_DECOMPOSED, L.MODE_POSITION, L.MODE_SWING) == (
        LegCommand.MODE_IDLE, LegCommand.MODE_SUPPORT, LegCommand.MODE_DECOMPOSED, LegCommand.MODE_POSITION,
        LegCommand.MODE_SWING)
    assert (L.FAULT_STALE_SENSORS, L.FAULT_STALE_COMMAND, L.FAULT_BAD_INPUT, L.FAULT_UNREACHABLE) == (
        LegState.FAULT_STALE_SENSORS, LegState.FAULT_STALE_COMMAND, LegState.FAULT_BAD_INPUT,
        LegState.FAULT_UNREACHABLE)


def test_support_force_error_drives_the_vertical_valve_open(leg):
    u, st = leg.step(0.0, reading(0.0, force=(0, 2000.0, 0)), support(0.0, (0, 0, 2000.0)))  # wants 8000 N
    assert st.fault == L.FAULT_NONE and st.mode == L.MODE_SUPPORT
    assert u[1] > 0
    assert st.foot_force == pytest.approx([0, 0, 500.0], abs=1e-6)     # 2000 N / |K_v|
    assert st.contact


def test_state_reports_foot_in_the_body_frame(leg):
    q = np.array([0.15, 0.1, np.pi / 2])
    _, st = leg.step(0.0, reading(0.0, joints=q), support(0.0))
    # the structure gives under the 2 kN on the vertical piston (k_leg, Fig. 38): the foot is lower
    assert st.foot_position == pytest.approx(leg.hip + K.forward(q - st.actuator_force / leg.k_leg))
    unloaded = leg.hip + K.forward(q)
    assert st.foot_position[2] - unloaded[2] == pytest.approx(abs(K.DEFAULT_GEOMETRY.k_v) * 2000.0 / leg.k_leg[1],
                                                              rel=0.05)


@pytest.mark.parametrize('bad, field', [
    (dict(joints=(np.nan, 0.1, 1.5)), 'position'),
    (dict(joints=(0.9, 0.1, 1.5)), 'position[0]'),
    (dict(velocity=(0, 40.0, 0)), 'velocity'),
])
def test_bad_sensor_reading_closes_the_valves_and_names_the_field(leg, bad, field):
    u, st = leg.step(0.0, reading(0.0, **bad), support(0.0))
    assert st.fault == L.FAULT_BAD_INPUT and field in st.reason
    assert u.tolist() == [0.0, 0.0, 0.0]


def test_pressure_out_of_range_is_bad_input(leg):
    r = reading(0.0)
    r = L.Reading(r.stamp, r.position, r.velocity, r.pa * 0 + 9e7, r.pb, r.supply)
    _, st = leg.step(0.0, r, support(0.0))
    assert st.fault == L.FAULT_BAD_INPUT and 'pressure_a' in st.reason


def test_stale_sensors_close_the_valves_then_recover(leg):
    u, st = leg.step(1.0, reading(0.0), support(1.0))
    assert st.fault == L.FAULT_STALE_SENSORS and 'old' in st.reason and not u.any()
    u, st = leg.step(1.04, reading(1.04), support(1.04))
    assert st.fault == L.FAULT_NONE and u[1] != 0


@pytest.mark.parametrize('cmd, fault, field', [
    (support(0.0, leg_id=2), L.FAULT_BAD_INPUT, 'leg_id'),
    (support(0.0, (np.nan, 0, 1000)), L.FAULT_BAD_INPUT, 'force'),
    (support(0.0, (0, 0, 1e6)), L.FAULT_BAD_INPUT, 'force'),
    (L.Command(0.0, 1, L.MODE_SUPPORT, np.array([0, 0, 2000.0]), velocity=np.array([0, np.inf, 0])),
     L.FAULT_BAD_INPUT, 'velocity'),
    (L.Command(0.0, 1, L.MODE_SUPPORT, np.array([0, 0, 2000.0]), velocity=np.array([0, 0, -9.0])),
     L.FAULT_BAD_INPUT, 'velocity'),
    (L.Command(0.0, 1, 9), L.FAULT_BAD_INPUT, 'mode'),
    (L.Command(0.0, 1, L.MODE_POSITION, position=np.array([0.7, 5.0, -0.6])), L.FAULT_UNREACHABLE, 's_r'),
    (None, L.FAULT_STALE_COMMAND, 'no command'),
])
def test_bad_command_holds_position_and_says_why(leg, cmd, fault, field):
    q = np.array([0.15, 0.1, np.pi / 2])
    leg.step(0.0, reading(0.0, joints=q), L.Command(0.0, 1, L.MODE_IDLE))
    moved = q + np.array([0.0, 0.01, 0.0])                  # the piston drifts 10 mm down
    u, st = leg.step(DT, reading(DT, joints=moved), cmd)
    assert st.fault == fault and field in st.reason
    assert u[1] < 0 and u[0] == pytest.approx(0.0) and u[2] == pytest.approx(0.0)   # pulled back to the hold


def test_stale_command_holds_position_from_the_valves_null_damped_by_the_pressure_feedback(leg):
    leg.step(0.0, reading(0.0), support(0.0))
    u, st = leg.step(0.2, reading(0.2), support(0.0))
    assert st.fault == L.FAULT_STALE_COMMAND and st.mode == L.MODE_IDLE
    assert np.allclose(u, 0.0)                    # the hold starts at null, where the joints are
    u, _ = leg.step(0.24, reading(0.24, force=(0.0, 3000.0, 0.0)), support(0.0))
    kp = P['leg_control.hold_pressure_feedback'][1]
    assert kp > 0 and u[1] < 0                    # the cylinder's rising load is let off, not fought
    assert u[1] == pytest.approx(-kp * 1000.0 * (1 - DT / P['leg_control.swing_pressure_time']), rel=1e-6)


def test_position_mode_is_rate_limited_from_where_the_leg_is(leg):
    q = np.array([0.15, 0.1, np.pi / 2])
    goal = leg.hip + K.forward(q + np.array([0.0, 0.1, 0.0]))
    u, st = leg.step(0.0, reading(0.0, joints=q), L.Command(0.0, 1, L.MODE_POSITION, position=goal))
    assert st.fault == L.FAULT_NONE and st.mode == L.MODE_POSITION
    # the first reference step is speed * dt, not the whole 0.1 m: bumpless
    assert u[1] == pytest.approx(P['leg_control.swing_gain'][1] * P['leg_control.position_speed'][1] * DT)


def test_a_lagging_reference_closes_on_its_goal_at_the_braking_deceleration():
    """``position_braking``: the rotary reference runs at its rate limit, then decelerates
    (v <= sqrt(2 a lag)) and comes to rest on the goal without passing it; the default (1000,
    off) steps straight onto it at full rate, as the plain rate limit did."""
    q = np.array([0.15, 0.1, np.pi / 2])
    for braking, decelerates in ((1.0, True), (None, False)):
        over = {} if braking is None else {'leg_control.position_braking': [1000.0, 1000.0, braking]}
        leg = L.LegController(params.load(overrides=over), 1)
        goal = q + np.array([0.0, 0.0, 0.31])
        targets = []
        for _ in range(80):
            leg.position_loop(q, goal, np.zeros(3), np.zeros(3), np.zeros(3))
            targets.append(leg.target[2])
        rates = np.diff([q[2], *targets]) / DT
        assert rates.max() <= P['leg_control.position_speed'][2] + 1e-9
        assert max(targets) <= goal[2] + 1e-12 and targets[-1] == pytest.approx(goal[2])
        last = rates[rates > 1e-9][-1]
        if decelerates:   # the last steps slow down: at most sqrt(2 a lag) on the lag they start from
            lag = goal[2] - np.array([q[2], *targets[:-1]])
            assert np.all(rates <= np.sqrt(2.0 * braking * np.maximum(lag, 0.0)) + 1e-9)
            assert last < 0.3 * P['leg_control.position_speed'][2]
        else:
            assert last > 0.5 * P['leg_control.position_speed'][2]


def test_decomposed_mode_force_controls_vertical_and_positions_horizontal(leg):
    q = np.array([0.15, 0.1, np.pi / 2])
    goal = leg.hip + K.forward(q + np.array([0.02, 0.0, 0.0]))
    cmd = L.Command(0.0, 1, L.MODE_DECOMPOSED, np.array([0, 0, 2000.0]), goal)
    u, st = leg.step(0.0, reading(0.0, joints=q), cmd)
    assert st.mode == L.MODE_DECOMPOSED
    assert u[0] > 0 and u[1] > 0 and u[2] == pytest.approx(0.0, abs=1e-9)


def test_a_commanded_foot_velocity_moves_the_force_controlled_actuators_at_its_joint_speeds():
    """The same force error with and without a foot velocity: the voltages differ by
    support_feedforward x J^-1 v, in support mode and on decomposed mode's vertical alone."""
    q, v = np.array([0.15, 0.1, np.pi / 2]), np.array([0.0, 0.0, -0.05])     # the body rises at 5 cm/s
    goal = L.LegController(P, 1).hip + K.forward(q)
    speed = np.linalg.solve(K.jacobian(q), v)
    for mode in (L.MODE_SUPPORT, L.MODE_DECOMPOSED):
        still, moving = L.LegController(P, 1), L.LegController(P, 1)
        u0, _ = still.step(0.0, reading(0.0, joints=q), L.Command(0.0, 1, mode, np.array([0, 0, 600.0]), goal))
        u1, st = moving.step(0.0, reading(0.0, joints=q),
                             L.Command(0.0, 1, mode, np.array([0, 0, 600.0]), goal, velocity=v))
        assert st.fault == L.FAULT_NONE
        assert u1[1] - u0[1] == pytest.approx(P['leg_control.support_feedforward'][1] * speed[1])
        assert u1[1] > u0[1]            # the piston extends (k_v < 0: the foot goes down)
        assert u1[[0, 2]] == pytest.approx(u0[[0, 2]])


def test_switch_to_support_is_bumpless(leg):
    q = np.array([0.15, 0.1, np.pi / 2])
    goal = leg.hip + K.forward(q + np.array([0.0, 0.01, 0.0]))
    for k in range(5):
        u_pos, _ = leg.step(k * DT, reading(k * DT, joints=q), L.Command(k * DT, 1, L.MODE_POSITION, position=goal))
    # now support with a force equal to the estimate: the output continues from the last voltage
    t = 5 * DT
    u, st = leg.step(t, reading(t, joints=q, force=(0, 2000.0, 0)), support(t, (0, 0, 500.0)))
    assert 0.5 < u_pos[1] < 2.0
    assert u[1] == pytest.approx(u_pos[1], abs=0.05)


def test_coming_down_from_a_swing_the_horizontal_valves_start_at_null(leg):
    """The swing servo's horizontal voltages (its transient) are not carried into the force loop:
    on a foot stopped in the soil they would keep turning the leg against it."""
    q = np.array([0.15, 0.1, np.pi / 2])
    goal = leg.hip + K.forward(q + np.array([0.02, 0.01, -0.1]))
    for k in range(5):
        u_swing, _ = leg.step(k * DT, reading(k * DT, joints=q, force=(0.0, 0.0, 0.0)),
                              L.Command(k * DT, 1, L.MODE_SWING, position=goal))
    assert np.all(np.abs(u_swing) > 0.3)
    t = 5 * DT
    u, st = leg.step(t, reading(t, joints=q, force=(0.0, 0.0, 0.0)), support(t, (0.0, 0.0, 0.0)))
    assert st.mode == L.MODE_SUPPORT
    assert u[[0, 2]] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert u[1] == pytest.approx(u_swing[1], abs=0.05)                 # the vertical stays bumpless


def test_a_swing_touching_down_sheds_thrust_beyond_the_friction_guard():
    """In the air a swing is plain position control; once its vertical actuator carries half the
    contact force, the radial and rotary valves work against thrust beyond
    ``friction_guard_ratio`` times the measured normal force."""
    q = np.array([0.15, 0.1, np.pi / 2])

    def voltages(mode, foot_force):
        leg = L.LegController(P, 1)
        goal = leg.hip + K.forward(q)
        u, st = leg.step(0.0, reading(0.0, joints=q, force=K.actuator_forces(q, foot_force)),
                         L.Command(0.0, 1, mode, position=goal))
        return u, st

    airborne = np.array([40.0, -30.0, 50.0])       # inertia and noise of a leg in the air
    assert K.actuator_forces(q, airborne)[1] < 0.5 * P['leg_control.contact_force']
    assert voltages(L.MODE_SWING, airborne)[0] == pytest.approx(voltages(L.MODE_POSITION, airborne)[0], abs=1e-12)
    landing = np.array([250.0, -120.0, 700.0])
    u_swing, st = voltages(L.MODE_SWING, landing)
    assert st.mode == L.MODE_SWING
    u_position, _ = voltages(L.MODE_POSITION, landing)
    ratio = P['leg_control.friction_guard_ratio']
    excess = K.actuator_forces(q, np.r_[landing[:2] * (1.0 - ratio * 700.0 / np.hypot(*landing[:2])), 0.0])
    for k in (0, 2):
        assert np.sign(u_swing[k] - u_position[k]) == -np.sign(excess[k]) and abs(u_swing[k] - u_position[k]) > 0.1
    assert u_swing[1] == pytest.approx(u_position[1])


def test_end_of_stroke_near_is_reported(leg):
    _, st = leg.step(0.0, reading(0.0, joints=(0.15, P['leg.s_v_range'][1] - 0.005, np.pi / 2)), support(0.0))
    assert st.end_of_stroke_near
    _, st = leg.step(DT, reading(DT), support(DT))
    assert not st.end_of_stroke_near


def test_unknown_leg_id_is_refused():
    with pytest.raises(ValueError, match='leg_id'):
        L.LegController(P, 7)


def test_position_mode_feeds_the_reference_speed_forward(leg):
    q = np.array([0.15, 0.1, np.pi / 2])
    step = -0.005                                             # [rad] within one rate-limited step
    goal = leg.hip + K.forward(q + np.array([0.0, 0.0, step]))
    cmd = L.Command(0.0, 1, L.MODE_POSITION, position=goal)
    u, _ = leg.step(0.0, reading(0.0, joints=q, force=(0.0, 0.0, 0.0)), cmd)
    gain, damping = P['leg_control.swing_gain'][2], P['leg_control.swing_damping'][2]
    ff = P['leg_control.position_feedforward'][2]
    # at rest, the reference a step ahead: P on the step, damping and feedforward on its rate
    assert u[2] == pytest.approx(gain * step + (damping + ff) * step / DT, rel=1e-3)
    assert abs((damping + ff) * step / DT) > 10 * abs(gain * step)      # the feedforward moves the leg


def test_position_mode_pressure_feedback_answers_force_changes_not_steady_loads(leg):
    """The transient pressure feedback damps a leg on its oil; a steady load leaves no offset."""
    q = np.array([0.15, 0.1, np.pi / 2])
    goal = leg.hip + K.forward(q)
    k = P['leg_control.swing_pressure_feedback'][2]
    assert k > 0
    u = None
    for n in range(100):                                      # 4 s holding a steady 50 N m
        u, _ = leg.step(n * DT, reading(n * DT, joints=q, force=(0.0, 0.0, 50.0)),
                        L.Command(n * DT, 1, L.MODE_POSITION, position=goal))
    assert abs(u[2]) < 0.05 * k * 50.0
    t = 100 * DT                                              # the torque jumps by 100 N m
    u, _ = leg.step(t, reading(t, joints=q, force=(0.0, 0.0, 150.0)), L.Command(t, 1, L.MODE_POSITION, position=goal))
    assert u[2] == pytest.approx(-k * 100.0 * (1.0 - DT / P['leg_control.swing_pressure_time']), rel=0.1)


def test_decomposed_mode_sheds_thrust_beyond_the_friction_guard():
    """A decomposed leg's position loops keep the thrust they built; beyond ``friction_guard_ratio``
    of the normal force the radial and rotary valves work against it, inside it they leave it."""
    q = np.array([0.15, 0.1, np.pi / 2])
    ratio = P['leg_control.friction_guard_ratio']

    def voltages(foot_force, normal):
        leg = L.LegController(P, 1)
        goal = leg.hip + K.forward(q)                         # the place is where the pistons are
        tau = K.actuator_forces(q, foot_force)
        u, st = leg.step(0.0, reading(0.0, joints=q, force=tau),
                         L.Command(0.0, 1, L.MODE_DECOMPOSED, np.array([0.0, 0.0, normal]), goal))
        assert st.fault == L.FAULT_NONE and st.foot_force == pytest.approx(foot_force, abs=1e-6)
        return u

    inside = np.array([0.35 * ratio * 2000.0, -0.35 * ratio * 2000.0, 2000.0])
    assert voltages(inside, 2000.0)[[0, 2]] == pytest.approx([0.0, 0.0], abs=1e-9)
    beyond = np.array([0.3 * 2000.0, -0.2 * 2000.0, 2000.0])
    allowed = ratio * 2000.0 / np.hypot(*beyond[:2])
    excess = K.actuator_forces(q, np.r_[beyond[:2] * (1.0 - allowed), 0.0])
    u = voltages(beyond, 2000.0)
    for k in (0, 2):
        assert np.sign(u[k]) == -np.sign(excess[k]) and abs(u[k]) > 0.1
    # the normal force being taken off (unloading): the same thrust is now beyond the guard
    assert np.all(np.abs(voltages(inside, 200.0)[[0, 2]]) > 1e-3)

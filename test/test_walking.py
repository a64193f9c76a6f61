"""Walking closed loop on the offline machine: same modules as the graph, deterministic."""
import functools

import numpy as np
import pytest

from mecant_body_ctrl.controller import Operator
from mecant_bringup import analysis as A
from mecant_bringup.graph import record_run
from mecant_bringup.offline import OfflineMachine
from mecant_bringup.runs import load_run
from mecant_config import params

P = params.load()


def walk(scheme: str, seconds: float, scenario='flat', speed=0.1, overrides=None, forces=None, feet=None):
    """Walk offline; ``forces`` (a list) collects (t, true foot forces), ``feet`` (t, true foot positions,
    true foot forces) when given."""
    p = params.load(overrides={'body_control.leg_mode': scheme, **(overrides or {})})
    m = OfflineMachine(p, scenario)
    m.body.set_mode('walk')
    m.operator = Operator(velocity=np.array([speed, 0.0, 0.0]), deadman=True)
    rec, steps = [], set()

    def each(t):
        tr = m.sim.truth()
        rec.append((tr.position[0], tr.altitude, tr.roll, tr.pitch))
        steps.update(m.body.walking.gait.swings)
        if forces is not None:
            forces.append((t, tr.foot_force.copy()))
        if feet is not None:
            feet.append((t, tr.foot_position.copy(), tr.foot_force.copy()))
    try:
        m.run(seconds, each)
    finally:
        m.close()
    return np.array(rec), steps, m


@pytest.mark.parametrize('scheme', ['support', 'decomposed'])
def test_force_controlled_schemes_walk_forward_level_without_touching_the_belly(scheme):
    r, steps, _ = walk(scheme, 15.0)
    assert r[-1, 0] > 0.2                                   # moved forward
    assert steps == set(range(1, 7))                         # every leg stepped
    assert r[:, 1].min() > P['machine.belly_altitude'] + A.BELLY_CLEARANCE
    assert np.degrees(np.abs(r[:, 2:]).max()) < 5.0


def max_slip(forces) -> float:
    """Max F_t/F_n of the supporting feet after the 2 s start (``walk``'s ``forces``)."""
    t = np.array([r[0] for r in forces])
    f = np.transpose(np.array([r[1] for r in forces]), (1, 0, 2))[:, t >= 2.0]
    return A.slip_ratios(t[t >= 2.0], f)[0]


def test_the_friction_guard_keeps_decomposed_feet_from_slipping():
    """Decomposed (6.2): position loops keep the thrust they built while a leg's normal force
    comes and goes; with the friction guard the supporting feet stay below the walking target's 0.4."""
    ratios = {}
    for name, gain in (('guard', None), ('none', [0.0, 0.0, 0.0])):
        forces = []
        walk('decomposed', 20.0, speed=0.13, forces=forces,
             overrides=None if gain is None else {'leg_control.friction_guard_gain': gain})
        ratios[name] = max_slip(forces)
    assert ratios['guard'] < 0.4 and ratios['guard'] < 0.7 * ratios['none'], ratios


@functools.cache
def soft_walk(scheme: str, sinkage: bool = True) -> tuple[float, float]:
    """20 s of walking along soft_path's bog patches at 0.1 m/s, offline: the body origin's lowest
    altitude over the undisturbed surface [m] and the supporting feet's max F_t/F_n."""
    forces = []
    r, _, _ = walk(scheme, 20.0, scenario='soft_path', speed=0.1, forces=forces,
                   overrides=None if sinkage else {'body_control.sinkage_limit': 0.0})
    return float(r[:, 1].min()), max_slip(forces)


@pytest.mark.parametrize('scheme', ['support', 'decomposed'])
def test_on_soft_soil_the_supporting_feet_stay_below_the_friction_target_and_the_body_off_the_ground(scheme):
    """The walking target's max F_t/F_n < 0.4 and no belly contact, along the bog patches.
    Offline and so repeatable; the graph's 60 s runs are in docs/WALKING.md, Results."""
    lowest, slip = soft_walk(scheme)
    assert slip < 0.4
    assert lowest > P['machine.belly_altitude'] + A.BELLY_CLEARANCE


def test_the_altitude_is_held_over_the_surface_not_over_the_sunken_feet():
    """Over the feet as they are (4.1.3, ``sinkage_limit`` 0) the body comes down with them as they
    sink into the bog patches; held over the surface where they landed, it stays higher. The altitude
    is over the mean of the supporting feet: one bog foot of four, sunk d beyond the ignored
    ``sinkage_deadband``, raises it (d - deadband) / 4; on the stiffest bog (30 kN/m) a 3 kN four-leg
    share sinks d = 0.1 m, so the body stays at least 15 mm higher."""
    deadband = P['body_control.sinkage_deadband']
    assert soft_walk('support')[0] - soft_walk('support', sinkage=False)[0] > (3000.0 / 3.0e4 - deadband) / 4


def test_on_soft_soil_force_control_stays_level_where_position_control_tilts(tmp_path):
    """The thesis's claim, on the ROS graph and from the bags: walk_soft, same seeded run,
    both force-controlled schemes against the position-controlled baseline."""
    run = load_run('walk_soft')
    f = {}
    for scheme in ('support', 'decomposed', 'position'):
        bag = tmp_path / scheme
        record_run(run, bag, 30.0, overrides={'body_control.leg_mode': scheme})
        f[scheme] = A.walk_figures(A.read_bag(bag), run.settle)
    p = f["position"]
    for scheme in ('support', 'decomposed'):
        s = f[scheme]
        assert s['belly_contacts'] == 0 and s['max_attitude'] < 5.0, (scheme, f)
        # The target: at most half the baseline's RMS roll and pitch.
        assert s['rms_roll'] <= 0.5 * p['rms_roll'] and s['rms_pitch'] <= 0.5 * p['rms_pitch'], (scheme, f)
        assert s['energy'] < p['energy'] and s['interaction_force'] < p['interaction_force'], (scheme, f)


def touchdown_speeds(feet) -> np.ndarray:
    """Horizontal speed [m/s] over the ground of each foot as it touches down (the analysis's ground
    contact) after more than 0.2 s in the air (``walk``'s ``feet``)."""
    t = np.array([r[0] for r in feet])
    v = np.linalg.norm(np.gradient(np.array([r[1][:, :2] for r in feet]), t, axis=0), axis=2).T
    on = A.time_on_ground(t, np.array([r[2][:, 2] for r in feet]).T) >= 0.0
    out = []
    for k in range(6):
        down = np.flatnonzero(on[k])
        out += [v[k, j] for before, j in zip(down[:-1], down[1:]) if t[j] - t[before] > 0.2]
    return np.array(out)


def test_swinging_feet_meet_the_ground_slowly():
    """The swing servo (speed feedforward, transient pressure feedback, no speed-error damping) sets
    walk_soft's feet down at 0.033 m/s on average, 0.075 at most. With 10 V/(rad/s) of damping the rotary
    brakes at full valve where its rate-limited reference stops, and springs back off its oil: 0.15, 0.30."""
    feet = []
    walk('support', 20.0, scenario='soft_path', speed=0.1, feet=feet)
    v = touchdown_speeds(feet)
    assert len(v) >= 10 and v.mean() < 0.1 and v.max() < 0.2, v

"""The whole graph in one process on closed-loop runs; metrics read back from the recorded bag."""
import numpy as np

from mecant_bringup import analysis as A
from mecant_bringup.graph import MachineGraph
from mecant_bringup.recorder import BagRecorder
from mecant_bringup.runs import load_run
from mecant_config import params

P = params.load()
SHARE = P['machine.mass'] * P['machine.gravity'] / 6


def run_and_record(name, tmp_path, duration=None):
    run = load_run(name)
    bag = tmp_path / name
    with MachineGraph(run=run) as g:
        rec = BagRecorder(g.helper('recorder'), bag)
        g.run(duration or run.duration)
        rec.close()
        log = g.driver.log
    return run, A.read_bag(bag), log


def test_soft_soil_stand_keeps_level_while_a_foot_sinks(tmp_path):
    run, s, log = run_and_record('soft_soil_stand', tmp_path)
    assert any('soil' in line and 'ok' in line for line in log)
    results = A.evaluate(s, run.metrics, run.settle)
    assert results['soil_sinkage'][2], results['soil_sinkage'][3]     # a foot sank >= 50 mm
    assert results['soil_attitude'][2], results['soil_attitude'][3]   # |roll|, |pitch| <= 2 deg
    # the bag holds the truth topics under their names, and every leg's state and command
    for topic in ('/sim/truth/odom', '/sim/truth/sinkage', '/sim/truth/leg_1/foot_force', '/leg_6/state',
                  '/leg_6/command', '/body/wrench_reference', '/clock', '/imu'):
        assert s.topics.get(topic, 0) > 0, topic


def test_support_release_foot_follows_the_ground_down_and_carries_again(tmp_path):
    run, s, log = run_and_record('support_release', tmp_path, duration=6.0)
    assert any("released support 'fork'" in line for line in log), log
    t, fz = s.true_t[2], s.true[2][:, 2]
    assert np.mean(fz[(t > 2.5) & (t < 3.0)]) > 0.5 * SHARE          # standing on the fork
    late = (t > 4.5)
    assert np.mean(fz[late]) > 0.5 * SHARE                              # force control found the floor
    after = s.t > 3.0
    assert np.degrees(np.max(np.abs(s.roll[after]))) < 6.0
    assert np.degrees(np.max(np.abs(s.pitch[after]))) < 6.0
    results = A.evaluate(s, run.metrics, run.settle)
    for name in ('release_altitude', 'release_attitude'):   # <= 30 mm outside the two levels, <= 3 deg
        assert results[name][2], results[name][3]


def test_stand_up_from_the_belly_to_the_nominal_altitude_level(tmp_path):
    run, s, log = run_and_record('stand_up', tmp_path)
    results = A.evaluate(s, run.metrics, run.settle)
    assert s.altitude[0] < 0.45                                          # started on the belly
    assert results['stand_altitude'][2], results['stand_altitude'][3]   # within 30 mm of 0.61 m
    assert results['stand_level'][2], results['stand_level'][3]


def _altitude_attitude_failures(tmp_path) -> list[str]:
    """What the altitude_attitude run missed (empty: every check met)."""
    run, s, log = run_and_record('altitude_attitude', tmp_path)
    if sum('push' in line and 'ok' in line for line in log) != 4:           # two couples
        return [f'the pushes were not all applied: {log}']
    results = A.evaluate(s, run.metrics, run.settle)
    out = []
    for name in ('roll_recovery', 'pitch_recovery'):       # back in the 0.5 deg dead zone within 1 s
        if not results[name][2] or '1 disturbance' not in results[name][3]:   # the couple tilted it beyond 2 deg
            out.append(f'{name}: {results[name][3]}')
    for name in ('altitude_step_time', 'altitude_overshoot', 'altitude_hold', 'force_sum'):
        if not results[name][2]:
            out.append(f'{name}: {results[name][3]}')
    return out


def test_altitude_attitude_recovers_five_degrees_and_follows_the_altitude_steps(tmp_path):
    """The Figs. 80-83 run: every check met."""
    failures = _altitude_attitude_failures(tmp_path)
    assert not failures, failures


def test_at_20_ms_per_hop_the_legs_carry_the_force_order_of_the_altitude_steps():
    """Offline, every hop 20 ms late: the legs' estimated forces sum to within 10 % of the order
    (95 % of samples) through the altitude steps and couples, because the supporting legs move at the
    speed the altitude ramp asks (their valves' feedforward) instead of needing a force error for it;
    without that feedforward the same run misses (0.111 of the order)."""
    from mecant_bringup.offline import play
    from mecant_config.timing import delays
    run = load_run('altitude_attitude')
    for feedforward, ok in ((P['leg_control.support_feedforward'], True), ([0.0, 0.0, 0.0], False)):
        overrides = {**delays(0.02), 'leg_control.support_feedforward': feedforward}
        result = A.force_sum(play(run, run.duration, overrides=overrides, series=True)[1], run.settle)['force_sum']
        assert result[2] == ok, result[3]

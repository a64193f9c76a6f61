"""Fail safe, on the graph's own computation (the offline runner: the same lockstep as the nodes):
a lost commander, a burst of bad commands, the dead-man, a full stick in motion mode.
The same faults from outside, against the graph as processes, are in test_faults.py."""

from mecant_body_ctrl.controller import Operator
from mecant_body_ctrl.lockstep import BodyLockstep
from mecant_bringup import analysis as A
from mecant_bringup import faults as F
from mecant_bringup.graph import record_run
from mecant_bringup.runs import load_run
from mecant_config import params
from mecant_config.timing import to_ns

P = params.load()


def test_a_lost_body_controller_leaves_every_leg_holding_within_20_mm_and_1_degree():
    r = F.lost_body_controller(P)
    assert r['legs_commanded'] == [1, 2, 3, 4, 5, 6] and r['holding']
    assert r['displacement'] <= 0.020 and r['attitude'] <= 1.0
    assert r['voltage'] < 0.1                      # valves about null: holding, not ringing


def test_a_burst_of_bad_commands_faults_the_leg_which_returns_to_the_support_after_it():
    r = F.bad_command_burst(P)
    assert r['faulted'] and r['left_support']
    assert r['back_after'] < 2.0 and r['stayed'] and r['fault_after'] == 0
    assert r['attitude'] <= 3.0


def test_silence_counts_as_the_dead_man_released_after_joy_timeout():
    sch = BodyLockstep(P, operator=True)
    sch.put_joy(to_ns(5.0), Operator(deadman=True))
    assert sch.operator_at(to_ns(5.0 + P['body_control.joy_timeout'] - 0.01)).deadman
    assert not sch.operator_at(to_ns(5.0 + P['body_control.joy_timeout'] + 0.01)).deadman


def test_the_dead_man_zeroes_the_velocity_references_within_half_a_second_and_the_body_rests_within_one():
    r = F.deadman_silence(P)
    assert r['moving'] > 0.1
    assert r['reference_zero'] <= 0.5 + 0.04       # one body cycle of slack
    assert r['stopped'] <= 1.0                     # it stops going on within 1 s of the last /joy
    assert r['speed_after_1s'] < 0.05              # what is left is its sway back on the legs, dying out


def test_full_stick_in_motion_mode_stops_at_the_legs_reach_level(tmp_path):
    run = load_run('full_stick')
    bag = tmp_path / 'bag'
    record_run(run, bag)
    results = A.evaluate(A.read_bag(bag), run.metrics, run.settle)
    for name in ('reach_travel', 'reach_level', 'reach_rest'):
        assert results[name][2], results[name][3]
    assert results['reach_travel'][0] > 0.15       # it did move, to the edge



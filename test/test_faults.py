"""Faults from outside (:mod:`mecant_bringup.outside`): the graph as OS processes started as the
README says, and an own rclpy client that kills nodes, publishes rogue commands and watches the
truth. Each bound is the issue's: hold within 20 mm and 1 deg, <= 5 deg, a body cycle to notice."""
from mecant_bringup import outside as O


def test_a_killed_body_controller_leaves_every_leg_holding_within_20_mm_and_1_degree():
    r = O.killed_body_controller()
    assert r['went_on'], 'the legs did not go on without the body controller'
    assert r['holding'] and r['said'], r
    assert r['dz'] <= 0.020 and r['attitude'] <= 1.0, r


def test_a_rogue_command_publisher_is_named_and_the_leg_supports_again_once_it_stops():
    r = O.rogue_command_publisher()
    assert r['named'], 'the leg did not name the second publisher'
    assert r['back_after'] < 5.0 and r['attitude'] < 5.0, r


def test_a_killed_leg_controller_is_dropped_within_a_body_cycle_and_rejoins():
    r = O.killed_leg_controller()
    assert r['dropped_after'] <= 0.2 + 0.05, r          # 0.2 s stale-leg timeout, one body cycle of slack
    assert r['attitude'] < 5.0 and r['rejoined_after'] < 10.0, r


def test_a_killed_joystick_counts_as_the_dead_man_released():
    r = O.killed_joystick()
    assert r['held'] and r['released_after'] <= 0.25 + 0.05, r   # body_control.joy_timeout, a body cycle


def test_a_starved_computer_slows_the_paced_graph_says_so_and_leaves_its_result_unchanged(tmp_path):
    r = O.starved_computer(out=tmp_path)
    assert r['wall'] > r['duration'] and r['said'], r
    assert r['same_digest']

"""Run files, joystick sources and the bag metrics on synthetic data."""

import numpy as np
import pytest

from mecant_bringup import analysis as A
from mecant_bringup.joy import JS_AXIS, JS_BUTTON, JS_EVENT, Keyboard, Radio, Script, decode_js_events
from mecant_config import params
from mecant_bringup.runs import RunError, available_runs, load_run, parse_run


@pytest.mark.parametrize('name', available_runs())
def test_every_shipped_run_loads(name):
    run = load_run(name)
    assert run.name == name and run.duration > run.settle


@pytest.mark.parametrize('data, key', [
    ({'name': 'x', 'scenario': 'flat', 'duration': 5, 'evnts': []}, 'evnts'),
    ({'name': 'x', 'scenario': 'flat', 'duration': -1}, 'duration'),
    ({'name': 'x', 'scenario': 'flat', 'duration': 5, 'mode': 'fly'}, 'mode'),
    ({'name': 'x', 'scenario': 'flat', 'duration': 5, 'events': [{'t': 1, 'jump': 1}]}, r'events\[0\]'),
    ({'name': 'x', 'scenario': 'flat', 'duration': 5, 'metrics': ['speed']}, 'metrics'),
    ({'name': 'x', 'duration': 5}, 'scenario'),
])
def test_bad_run_names_the_key(data, key):
    with pytest.raises(RunError, match=key):
        parse_run(data)


def test_js_events_update_axes_and_buttons():
    axes, buttons = [0.0] * 8, [0] * 12
    data = JS_EVENT.pack(0, 32767, JS_AXIS, 1) + JS_EVENT.pack(0, -16384, JS_AXIS, 0) + JS_EVENT.pack(0, 1, JS_BUTTON, 4)
    decode_js_events(data, axes, buttons)
    assert axes[1] == pytest.approx(1.0) and axes[0] == pytest.approx(-0.5, abs=1e-4) and buttons[4] == 1


def test_keyboard_axes_return_to_zero_and_space_toggles_enable():
    k = Keyboard(hold=0.3)
    k.feed('w', now=0.0)
    k.feed(' ', now=0.0)
    axes, buttons = k.read(now=0.1)
    assert axes[1] == 0.5 and buttons[4] == 1
    axes, _ = k.read(now=0.5)
    assert axes[1] == 0.0


def test_the_radio_asks_once_per_press_for_a_mode_or_an_altitude_step():
    p = params.load()
    radio, k = Radio(p), Keyboard()
    k.feed('4')                                         # walk
    _, buttons = k.read()
    assert radio.update(buttons) == [('mode', 'walk')]
    assert radio.update(k.read()[1]) == []              # a key press is one press
    held = [0] * 12
    held[p['operator.altitude_up_button']] = 1
    assert radio.update(held) == [('altitude', p['operator.altitude_step'])]
    assert radio.update(held) == []                     # held down: still one request
    k.feed('-')
    assert radio.update(k.read()[1]) == [('altitude', -p['operator.altitude_step'])]


def test_script_holds_each_entry_until_the_next():
    s = Script([{'t': 1.0, 'axes': [0, 1], 'buttons': [1]}, {'t': 2.0, 'axes': [0, 0], 'buttons': [0]}])
    assert s.read(0.5) is None
    assert s.read(1.5) == ([0.0, 1.0], [1])
    assert s.read(2.5) == ([0.0, 0.0], [0])


def series(roll_deg):
    t = np.arange(len(roll_deg)) * 0.01
    return A.Series(t=t, altitude=np.full(len(t), 0.61), roll=np.radians(roll_deg), pitch=np.zeros(len(t)),
                    xy=np.zeros((len(t), 2)))


def test_attitude_recovery_measures_from_the_peak_back_into_the_dead_zone():
    roll = np.concatenate([np.zeros(300), np.linspace(0, 5, 30), np.linspace(5, 0.2, 80), np.full(200, 0.2)])
    r = A.attitude_recovery(series(roll), settle=1.0)['roll_recovery']
    assert r[0] == pytest.approx(0.76, abs=0.02) and r[2]          # 5 deg peak to 0.5 deg: 76 samples
    slow = np.concatenate([np.zeros(300), np.linspace(0, 5, 30), np.linspace(5, 0.2, 200), np.full(100, 0.2)])
    assert not A.attitude_recovery(series(slow), settle=1.0)['roll_recovery'][2]


def test_time_on_ground_restarts_at_every_touch_down():
    t = np.arange(10) * 0.01
    fn = np.array([[0, 600, 600, 600, 0, 0, 700, 700, 700, 700]], float)
    on = A.time_on_ground(t, fn)[0]
    assert on[:4] == pytest.approx([-1, 0.0, 0.01, 0.02])
    assert on[4] == -1 and on[6:] == pytest.approx([0.0, 0.01, 0.02, 0.03])


def test_slip_risk_is_of_the_supporting_feet_the_touch_down_peak_apart():
    s = series(np.zeros(200))
    force = np.tile([100.0, 0.0, 2000.0], (200, 1))      # 0.05 of the normal force ...
    force[:100] = 0.0                                    # ... after a touch-down at 1 s
    force[100:102] = [560.0, 0.0, 700.0]                 # whose impact skids (0.8 for 20 ms)
    s.true_t = {i: s.t for i in range(1, 7)}
    s.true = {i: force for i in range(1, 7)}
    f = A.walk_figures(s, settle=0.5)
    assert f['max_slip_ratio'] == pytest.approx(0.05)
    assert f['touchdown_slip_ratio'] == pytest.approx(0.8)
    row = A.slip_ratio(s, 0.5)['max_slip_ratio']
    assert row[2] and '0.80 including the first 100 ms' in row[3]


def test_walking_speed_is_over_the_time_the_dead_man_is_held():
    s = series(np.zeros(1000))                        # 10 s
    s.xy = np.c_[np.clip(s.t - 2.0, 0.0, 6.0) * 0.1, np.zeros(1000)]   # 0.1 m/s from 2 s to 8 s
    s.body_t = s.t
    s.deadman = (s.t >= 2.0) & (s.t < 8.0)
    s.altitude_ref = np.full(1000, 0.61)
    assert A.walk_figures(s, settle=0.5)['speed'] == pytest.approx(0.1, rel=0.01)

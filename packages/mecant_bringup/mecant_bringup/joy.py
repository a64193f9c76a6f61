"""Joystick sources for ``scripts/teleop_joy.py``: a Linux gamepad, the keyboard, a scripted sequence.

Each source gives the current ``(axes, buttons)`` state or ``None`` when it
has nothing to say (gamepad unplugged): then nothing is published, and the
body controller counts 0.5 s without ``/joy`` as the dead-man released.
Axis and button numbers follow the body controller's defaults
(``joy.axis_vx`` = 1, ``joy.axis_vy`` = 0, ``joy.axis_wz`` = 3,
``joy.enable_button`` = 4). Pure Python.
"""
from __future__ import annotations

import os
import struct
import time

import yaml

__all__ = ['JsDevice', 'Keyboard', 'Script', 'Radio', 'decode_js_events']

JS_EVENT = struct.Struct('<IhBB')    # time [ms], value, type, number (linux/joystick.h)
JS_BUTTON, JS_AXIS, JS_INIT = 0x01, 0x02, 0x80
N_AXES, N_BUTTONS = 8, 12


def decode_js_events(data: bytes, axes: list[float], buttons: list[int]) -> None:
    """Apply raw ``/dev/input/js*`` events to the state lists (axes scaled to [-1, 1])."""
    for k in range(0, len(data) - JS_EVENT.size + 1, JS_EVENT.size):
        _t, value, kind, number = JS_EVENT.unpack_from(data, k)
        kind &= ~JS_INIT
        if kind == JS_AXIS and number < len(axes):
            axes[number] = max(-1.0, min(1.0, value / 32767.0))
        elif kind == JS_BUTTON and number < len(buttons):
            buttons[number] = 1 if value else 0


class JsDevice:
    """A Linux joystick device; survives unplugging and picks the pad up again when it returns."""

    def __init__(self, path: str = '/dev/input/js0', log=print):
        self.path, self.log = path, log
        self.fd = None
        self.axes, self.buttons = [0.0] * N_AXES, [0] * N_BUTTONS
        self._next_try = 0.0

    def _open(self):
        try:
            self.fd = os.open(self.path, os.O_RDONLY | os.O_NONBLOCK)
            self.axes, self.buttons = [0.0] * N_AXES, [0] * N_BUTTONS
            self.log(f'teleop: {self.path} connected')
        except OSError:
            self.fd = None
            self._next_try = time.monotonic() + 1.0

    def read(self):
        if self.fd is None:
            if time.monotonic() >= self._next_try:
                self._open()
            if self.fd is None:
                return None
        try:
            while True:
                data = os.read(self.fd, JS_EVENT.size * 64)
                if not data:
                    break
                decode_js_events(data, self.axes, self.buttons)
        except BlockingIOError:
            pass
        except OSError:                       # unplugged
            self.log(f'teleop: {self.path} lost; publishing nothing (dead-man released) until it returns')
            os.close(self.fd)
            self.fd = None
            self._next_try = time.monotonic() + 1.0
            return None
        return list(self.axes), list(self.buttons)


class Keyboard:
    """Keys to axes: w/s forward, a/d left/right, q/e yaw, space toggles the enable (dead-man) button;
    1-4 press the radio's mode buttons (stand, motion, utility, walk), + and - its altitude buttons.

    ``feed(char)`` with each key press; an axis returns to zero ``hold``
    seconds after its last key press (terminals give no key-up events); a
    button key holds its button for one :meth:`read`.
    """

    KEYS = {'w': (1, 1.0), 's': (1, -1.0), 'a': (0, 1.0), 'd': (0, -1.0), 'q': (3, 1.0), 'e': (3, -1.0)}
    HELP = ('w/s forward/back, a/d left/right, q/e turn (each press a half step; released after 0.3 s), '
            'space dead-man on/off, 1 stand, 2 motion, 3 utility, 4 walk, +/- altitude, Ctrl-C quits')

    def __init__(self, hold: float = 0.3, step: float = 0.5, buttons: dict[str, int] | None = None):
        self.hold, self.step = hold, step
        self.axes, self.buttons = [0.0] * N_AXES, [0] * N_BUTTONS
        self.pressed: dict[int, float] = {}
        self.button_keys = buttons or {'1': 0, '2': 1, '3': 2, '4': 3, '+': 5, '=': 5, '-': 6}
        self._pulse: set[int] = set()

    def feed(self, ch: str, now: float | None = None):
        now = time.monotonic() if now is None else now
        if ch == ' ':
            self.buttons[4] ^= 1
        elif ch in self.button_keys:
            self._pulse.add(self.button_keys[ch])
        elif ch in self.KEYS:
            axis, sign = self.KEYS[ch]
            self.axes[axis] = max(-1.0, min(1.0, self.axes[axis] + sign * self.step))
            self.pressed[axis] = now

    def read(self, now: float | None = None):
        now = time.monotonic() if now is None else now
        for axis, t in list(self.pressed.items()):
            if now - t > self.hold:
                self.axes[axis] = 0.0
                del self.pressed[axis]
        buttons = list(self.buttons)
        for b in self._pulse:
            buttons[b] = 1
        self._pulse.clear()
        return list(self.axes), buttons


class Script:
    """A timed sequence ``[{t, axes, buttons}]`` (a YAML list, or a run file's ``joy:``); held between entries."""

    def __init__(self, entries: list[dict]):
        self.entries = sorted(entries, key=lambda e: e['t'])
        self.end = self.entries[-1]['t'] if self.entries else 0.0

    @classmethod
    def load(cls, path: str) -> 'Script':
        data = yaml.safe_load(open(path))
        entries = data.get('joy', []) if isinstance(data, dict) else data
        for i, e in enumerate(entries):
            if not isinstance(e, dict) or not {'t', 'axes', 'buttons'} <= set(e):
                raise ValueError(f'{path}: joy[{i}] needs t, axes and buttons')
        return cls(entries)

    def read(self, t: float):
        current = None
        for e in self.entries:
            if e['t'] <= t + 1e-9:
                current = e
        if current is None:
            return None
        return [float(a) for a in current['axes']], [int(b) for b in current['buttons']]


class Radio:
    """The operator's radio: joystick buttons that ask for a body mode or an altitude step
    (``operator.*`` parameters). :meth:`update` with each ``buttons`` state gives the requests of
    the buttons pressed since the last state: ``('mode', name)`` or ``('altitude', +-step)``."""

    MODES = ('stand', 'motion', 'utility', 'walk')

    def __init__(self, p: dict):
        self.map = {p[f'operator.{m}_button']: ('mode', m) for m in self.MODES}
        step = p['operator.altitude_step']
        self.map[p['operator.altitude_up_button']] = ('altitude', step)
        self.map[p['operator.altitude_down_button']] = ('altitude', -step)
        self._last: list[int] = []

    def update(self, buttons: list[int]) -> list[tuple[str, object]]:
        last, self._last = self._last, list(buttons)
        return [self.map[b] for b in sorted(self.map) if b < len(buttons) and buttons[b]
                and not (b < len(last) and last[b])]

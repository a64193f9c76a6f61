"""The operator on a node: a joystick source published as ``/joy``, its radio buttons as service calls.

:class:`Teleop` reads a source of :mod:`mecant_bringup.joy` (gamepad,
keyboard, script) ``rate`` times a second of wall time, publishes what it
gives on ``/joy`` (nothing while it gives nothing: the body controller then
counts the dead-man released) and turns the radio's button presses
(:class:`mecant_bringup.joy.Radio`) into ``body/set_mode`` and
``body/set_altitude`` calls, logging each answer. :func:`keyboard_reader`
puts the terminal in cbreak mode for the keyboard source and restores it.
"""
from __future__ import annotations

import contextlib
import sys
from typing import Callable

from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import Joy

from mecant_msgs.msg import BodyState
from mecant_msgs.srv import SetAltitude, SetBodyMode

from .joy import Radio

__all__ = ['Teleop', 'keyboard_reader']


class Teleop:
    """Publishes ``read()`` (axes, buttons) or None on ``/joy``; radio buttons call the body's services.

    ``read`` is first called once the body controller's services are there (with one process per
    node they are discovered a second or more after the start), so a scripted joystick's time starts
    with a machine that can answer it."""

    def __init__(self, node, read: Callable[[], tuple[list[float], list[int]] | None], p: dict, rate: float = 20.0):
        self.node, self.read = node, read
        self.radio = Radio(p)
        self.pub = node.create_publisher(Joy, 'joy', 10)
        self.mode_client = node.create_client(SetBodyMode, 'body/set_mode')
        self.altitude_client = node.create_client(SetAltitude, 'body/set_altitude')
        self.altitude_ref = p['machine.nominal_altitude']
        self.mode = 'stand'
        self.answers: list[str] = []
        self.started = False
        node.create_subscription(BodyState, 'body/state', self._on_state, 10)
        node.create_timer(1.0 / rate, self.tick, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _on_state(self, m: BodyState) -> None:
        self.altitude_ref = m.altitude_reference
        self.mode = Radio.MODES[m.mode] if m.mode < len(Radio.MODES) else str(m.mode)

    def tick(self) -> None:
        if not self.started:
            if not self.mode_client.service_is_ready():
                return
            self.started = True
        state = self.read()
        if state is None:
            return
        axes, buttons = state
        m = Joy(axes=[float(a) for a in axes], buttons=[int(b) for b in buttons])
        m.header.stamp = self.node.get_clock().now().to_msg()
        self.pub.publish(m)
        for kind, value in self.radio.update(buttons):
            if kind == 'mode':
                self._call(self.mode_client, SetBodyMode.Request(mode=Radio.MODES.index(value)), f'mode {value}')
            else:
                target = round(self.altitude_ref + value, 3)
                self._call(self.altitude_client, SetAltitude.Request(altitude=target), f'altitude {target:.3f} m')

    def _call(self, client, request, what: str) -> None:
        if not client.service_is_ready():
            return self._answer(f'{what}: the body controller is not there')
        client.call_async(request).add_done_callback(
            lambda f: self._answer(f'{what}: {"ok" if f.result().success else "refused"} {f.result().message}'))

    def _answer(self, text: str) -> None:
        self.answers.append(text)
        self.node.get_logger().info(f'radio: {text}')


@contextlib.contextmanager
def keyboard_reader(keyboard):
    """A ``read()`` for :class:`Teleop` from the terminal's keys fed to ``keyboard`` (cbreak mode,
    restored on exit)."""
    import select
    import termios
    import tty
    fd = sys.stdin.fileno()
    saved = termios.tcgetattr(fd)
    tty.setcbreak(fd)

    def read():
        while select.select([sys.stdin], [], [], 0)[0]:
            keyboard.feed(sys.stdin.read(1))
        return keyboard.read()
    try:
        yield read
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)

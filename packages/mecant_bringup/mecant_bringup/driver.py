"""The run driver: a run file's operator actions played through the graph's ROS interfaces.

:class:`RunDriver` is the scripted operator of the lockstep. At every sensor
sample instant ``T`` (learnt from the IMU sample stamped ``T``: reliable,
unlike the depth-1 ``/clock``) it waits until the body
controller has reported every cycle before ``T`` (``body/state``), makes the
service calls the run has at ``T`` (``body/set_mode``, ``body/set_altitude``,
``body/lift_legs``, ``sim/event``), waits for their answers and then sends
the joystick of ``T`` on ``/joy`` stamped ``T``. The simulator (with
``lockstep_operator``) does not step past ``T`` and the body controller does
not run a cycle at or after ``T`` before that message: every action takes
effect at the same instant in every run and every deployment.
"""
from __future__ import annotations

import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import Imu, Joy

from mecant_config.ros_params import drain, lockstep_qos
from mecant_config.timing import NS, grids, stamp_ns, to_s
from mecant_msgs.msg import BodyState
from mecant_msgs.srv import LiftLegs, SetAltitude, SetBodyMode, SimEvent

from .runs import MODES, Run, RunScript, describe

__all__ = ['RunDriver']

class RunDriver:
    """Plays a :class:`Run` from a helper ``node`` (following sim time) in lockstep with the graph."""

    def __init__(self, node: Node, run: Run, p: dict):
        self.node, self.run = node, run
        self.script = RunScript(run)
        g = grids(p)
        self.sample, self.body = g['sample'], g['body']
        self.k = 1                   # next sample instant to play
        self.clock = 0               # latest sample instant the simulator has published [ns]
        self.body_through = -1       # latest body/state stamp [ns]
        self.calls = 0               # service calls of the current instant not yet answered
        self.fired = False           # the current instant's calls are made
        self.log: list[str] = []
        self.joy_pub = node.create_publisher(Joy, 'joy', lockstep_qos())
        self.clients = {'altitude': node.create_client(SetAltitude, 'body/set_altitude'),
                        'mode': node.create_client(SetBodyMode, 'body/set_mode'),
                        'lift': node.create_client(LiftLegs, 'body/lift_legs'),
                        'sim': node.create_client(SimEvent, 'sim/event')}
        node.create_subscription(Imu, 'imu', self._on_sample, lockstep_qos())
        node.create_subscription(BodyState, 'body/state', self._on_body, lockstep_qos())
        self._since = time.monotonic()
        node.create_timer(0.02, self._watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME))

    @property
    def t(self) -> float:
        """The latest instant fully played [s]."""
        return to_s(self.sample.at(self.k - 1))

    def _on_sample(self, m: Imu) -> None:
        self.clock = max(self.clock, stamp_ns(m.header.stamp))
        self._advance()

    def _on_body(self, m: BodyState) -> None:
        self.body_through = max(self.body_through, stamp_ns(m.header.stamp))
        self._advance()

    def _watchdog(self) -> None:
        """Once it has made no progress for a moment: take what waits in the driver's subscriptions
        (:func:`~mecant_config.ros_params.drain`) and try again (the graph's services may have been
        matched since the last message: the first instant waits for them)."""
        if time.monotonic() - self._since > 0.02:
            drain(self.node, ('/imu', '/body/state'))
            self._advance()

    def _advance(self) -> None:
        if self.k == 1 and not all(c.service_is_ready() for c in self.clients.values()):
            return                   # a request sent before its server is matched would be lost
        while self.calls == 0:
            t = self.sample.at(self.k)
            before = self.body.last(t, strict=True)
            if t > self.clock or (before is not None and self.body_through < before):
                return
            if not self.fired:
                self.fired = True
                for e in self.script.actions(to_s(t)):
                    self._fire(e)
                if self.calls:
                    return
            axes, buttons = self.script.joy(to_s(t))
            m = Joy(axes=axes, buttons=buttons)
            m.header.stamp.sec, m.header.stamp.nanosec = t // NS, t % NS
            self.joy_pub.publish(m)
            self._since = time.monotonic()
            self.k += 1
            self.fired = False

    def _answered(self, what: str):
        def done(fut):
            res = fut.result()
            self.log.append(f'{what}: {"ok" if res.success else "refused"} {res.message}'.strip())
            self.calls -= 1
            self._advance()
        return done

    def _call(self, client: str, request, what: str) -> None:
        self.calls += 1
        self.clients[client].call_async(request).add_done_callback(self._answered(what))

    def _fire(self, e: dict) -> None:
        what = describe(e) if e['t'] > 0 or 'mode' not in e else f'mode {e["mode"]}'
        if 'altitude' in e:
            self._call('altitude', SetAltitude.Request(altitude=float(e['altitude'])), what)
        elif 'mode' in e:
            self._call('mode', SetBodyMode.Request(mode=MODES.index(e['mode'])), what)
        elif 'lift' in e:
            self._call('lift', LiftLegs.Request(legs=[int(i) for i in e['lift']]), what)
        elif 'release_support' in e:
            self._call('sim', SimEvent.Request(event=SimEvent.Request.RELEASE_SUPPORT,
                                               leg_id=int(e['release_support'])), what)
        elif 'soil' in e:
            self._call('sim', SimEvent.Request(event=SimEvent.Request.SET_SOIL, patch=e['soil']['patch'],
                                               value=float(e['soil']['value'])), what)
        elif 'push' in e:
            push = e['push']
            req = SimEvent.Request(event=SimEvent.Request.PUSH, duration=float(push['duration']))
            req.force.x, req.force.y, req.force.z = (float(v) for v in push['force'])
            req.offset.x, req.offset.y, req.offset.z = (float(v) for v in push.get('offset', [0, 0, 0]))
            self._call('sim', req, what)

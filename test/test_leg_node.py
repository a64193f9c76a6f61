"""The leg controller node in-process under simulated time: I/O, bad input, recovery."""
import math
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray

from mecant_bringup.testing import sim_time_overrides
from mecant_config import params
from mecant_leg_ctrl.node import LegControllerNode
from mecant_msgs.msg import LegCommand, LegSensors, LegState, ValveCommand

P = params.load()
AREA_A = np.array([*P['hydraulics.area_a'], P['hydraulics.rot_displacement']])
AREA_B = np.array([*P['hydraulics.area_b'], P['hydraulics.rot_displacement']])


@pytest.fixture
def rig(mecant_nodes):
    graph = mecant_nodes
    node = graph.add(LegControllerNode(2, context=graph.context, parameter_overrides=sim_time_overrides()))
    io = graph.node('io')
    got = {'valve': [], 'state': [], 'diag': []}
    io.create_subscription(ValveCommand, 'leg_2/valve_command', got['valve'].append, 10)
    io.create_subscription(LegState, 'leg_2/state', got['state'].append, 10)
    io.create_subscription(DiagnosticArray, '/diagnostics', got['diag'].append, 10)
    sensors = io.create_publisher(LegSensors, 'leg_2/sensors', 10)
    command = io.create_publisher(LegCommand, 'leg_2/command', 10)

    def feed(seconds, sensor=True, cmd=True, leg_id=2, position=(0.15, 0.1, -math.pi / 2), fz=3000.0,
             actuator=2000.0, command_stamp=None, until=None):
        """Feed sensors and commands for ``seconds`` of sim time, or until ``until()`` holds (returned)."""
        for _ in range(int(round(seconds / 0.01))):
            if until is not None and until():
                return True
            stamp = io.get_clock().now().to_msg()
            if sensor:
                pb = np.full(3, 5e6)
                pa = (np.array([0.0, actuator, 0.0]) + pb * AREA_B) / AREA_A
                m = LegSensors(leg_id=2, position=list(position), velocity=[0.0] * 3, pressure_a=pa.tolist(),
                               pressure_b=pb.tolist(), supply_pressure=26.5e6)
                m.header.stamp = stamp
                sensors.publish(m)
            if cmd:
                c = LegCommand(leg_id=leg_id, mode=LegCommand.MODE_SUPPORT)
                c.force.z = fz
                c.header.stamp = stamp
                if command_stamp is not None:
                    c.header.stamp.sec, c.header.stamp.nanosec = int(command_stamp), 0
                command.publish(c)
            graph.advance(0.01, step=0.01)
        return until is None or until()

    return graph, node, got, feed


def recovered(got):
    """The leg reports no fault again (a loaded machine may take a few cycles more to deliver)."""
    return lambda: bool(got['state']) and got['state'][-1].fault == LegState.FAULT_NONE


def diag_messages(got):
    return [s.message for d in got['diag'] for s in d.status if s.name == 'mecant/leg_2']


def test_support_command_opens_the_vertical_valve_and_state_is_reported(rig):
    graph, node, got, feed = rig
    feed(0.4)
    assert got['valve'] and got['state']
    assert got['valve'][-1].voltage[1] > 0.0           # 12 kN wanted, 2 kN estimated
    st = got['state'][-1]
    assert st.fault == LegState.FAULT_NONE and st.mode == LegCommand.MODE_SUPPORT and st.contact
    assert st.foot_force.z == pytest.approx(500.0, rel=1e-6)
    assert st.foot_position.y == pytest.approx(-0.45 - 5 * 0.15, abs=1e-6)


def test_the_status_is_published_when_it_changes_and_once_a_second_while_it_holds(rig):
    graph, node, got, feed = rig
    feed(2.5)
    steady = [d for d in got['diag'] if d.status[0].name == 'mecant/leg_2']
    stamps = [d.header.stamp.sec + d.header.stamp.nanosec * 1e-9 for d in steady]
    assert [s.status[0].message for s in steady[-2:]] == ['ok', 'ok']
    assert 2 <= len(steady) <= 5 and np.diff(stamps[-2:]) == pytest.approx(1.0, abs=0.05)   # not every 40 ms
    feed(0.3, sensor=False)
    faulted = next(m.header.stamp for m in got['state'] if m.fault != LegState.FAULT_NONE)
    error = next(d for d in got['diag'] if d.status[0].level == d.status[0].ERROR)
    assert error.header.stamp == faulted, 'a fault is published in the cycle it appears'


def test_stale_sensors_close_the_valves_then_the_node_recovers(rig):
    graph, node, got, feed = rig
    feed(0.2)
    feed(0.3, sensor=False)
    assert got['valve'][-1].voltage.tolist() == [0.0, 0.0, 0.0]
    assert got['state'][-1].fault == LegState.FAULT_STALE_SENSORS
    assert any('sensor data' in m and 'old' in m for m in diag_messages(got))
    assert feed(1.0, until=recovered(got)), 'no recovery within 1 s of fresh sensor data'
    feed(0.05)
    assert got['valve'][-1].voltage[1] > 0


@pytest.mark.parametrize('kw, fault, text', [
    (dict(leg_id=5), LegState.FAULT_BAD_INPUT, 'leg_id'),
    (dict(fz=float('nan')), LegState.FAULT_BAD_INPUT, 'force'),
    (dict(position=(0.15, float('nan'), -math.pi / 2)), LegState.FAULT_BAD_INPUT, 'position'),
    (dict(actuator=5e5), LegState.FAULT_BAD_INPUT, 'pressure_a'),
    (dict(cmd=False), LegState.FAULT_STALE_COMMAND, 'command'),
])
def test_bad_input_is_refused_reported_and_recovered(rig, kw, fault, text):
    graph, node, got, feed = rig
    feed(0.2)
    feed(0.3, **kw)
    assert got['state'][-1].fault == fault
    assert any(text in m for m in diag_messages(got))
    assert all(abs(v) <= 5.0 for v in got['valve'][-1].voltage)
    assert feed(1.0, until=recovered(got)), 'no recovery within 1 s of good input'


def test_a_command_stamped_on_another_clock_is_refused_and_the_leg_holds(rig):
    graph, node, got, feed = rig
    feed(1.2)
    feed(0.3, command_stamp=time.time())           # wall time on a sim-time graph: from the future
    st = got['state'][-1]
    assert st.fault == LegState.FAULT_STALE_COMMAND and st.mode == LegCommand.MODE_IDLE
    assert any('ahead of this clock' in m for m in diag_messages(got))
    feed(0.3, command_stamp=0.0)                   # and from the far past
    assert any('old on this clock' in m for m in diag_messages(got))
    assert feed(1.0, until=recovered(got)), 'no recovery within 1 s of commands on this clock'


def test_a_second_publisher_on_the_command_topic_is_named_in_the_diagnostics(rig):
    graph, node, got, feed = rig
    rogue = graph.node('rogue').create_publisher(LegCommand, 'leg_2/command', 10)
    feed(0.1)
    assert graph.spin_until(lambda: any('2 publishers on /leg_2/command' in m and '/rogue' in m
                                        for m in diag_messages(got)), timeout=5.0, step=0.01)
    rogue.destroy()


def test_controller_can_be_switched_at_run_time(rig):
    from rclpy.parameter import Parameter
    graph, node, got, feed = rig
    feed(0.1)
    res = node.set_parameters([Parameter('leg_control.controller', value='fuzzy')])
    assert res[0].successful and type(node.core.controller).__name__ == 'FuzzyController'
    res = node.set_parameters([Parameter('leg_control.controller', value='pid')])
    assert not res[0].successful and 'leg_control.controller' in res[0].reason
    feed(0.1)
    assert got['state'][-1].fault == LegState.FAULT_NONE

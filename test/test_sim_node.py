"""The simulator node in-process: clock, sensors, truth, bad valve commands, services."""
import math

import pytest
from rclpy.parameter import Parameter
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray

from mecant_bringup.testing import sim_time_overrides
from mecant_msgs.msg import LegSensors, ValveCommand
from mecant_msgs.srv import ResetSim, SimEvent
from mecant_sim.node import SimulatorNode


@pytest.fixture
def rig(mecant_clocked_nodes):
    sim_graph = mecant_clocked_nodes
    g = sim_graph
    node = g.add(SimulatorNode(context=g.context))
    io = g.node('io', parameter_overrides=sim_time_overrides())
    got = {k: [] for k in ('clock', 'sensors', 'imu', 'odom', 'force', 'sink', 'diag')}
    io.create_subscription(Clock, '/clock', got['clock'].append, 10)
    io.create_subscription(LegSensors, 'leg_4/sensors', got['sensors'].append, qos_profile_sensor_data)
    io.create_subscription(Imu, 'imu', got['imu'].append, qos_profile_sensor_data)
    io.create_subscription(Odometry, '/sim/truth/odom', got['odom'].append, qos_profile_sensor_data)
    io.create_subscription(WrenchStamped, '/sim/truth/leg_4/foot_force', got['force'].append,
                           qos_profile_sensor_data)
    io.create_subscription(Float64MultiArray, '/sim/truth/sinkage', got['sink'].append, qos_profile_sensor_data)
    io.create_subscription(DiagnosticArray, '/diagnostics', got['diag'].append, 10)
    valves = {i: io.create_publisher(ValveCommand, f'leg_{i}/valve_command', 10) for i in range(1, 7)}

    def advance(seconds):
        """Step 10 ms at a time, each time spinning until its /clock messages are in (a loaded host
        must not overflow the subscription's queue)."""
        per_step = round(0.01 / node.p['sim.clock_period'])
        for _ in range(int(round(seconds / 0.01))):
            want = len(got['clock']) + per_step
            node.advance(0.01)
            g.spin_until(lambda: len(got['clock']) >= want, 1.0)
    g.spin_until(lambda: io.count_publishers('/clock') > 0, 2.0)
    return g, node, io, got, valves, advance



@pytest.mark.parametrize('lockstep, per_second', [(False, 200), (True, 100)])
def test_clock_comes_every_clock_period_on_timers_and_with_the_samples_in_the_lockstep(
        mecant_clocked_nodes, lockstep, per_second):
    node = mecant_clocked_nodes.add(SimulatorNode(context=mecant_clocked_nodes.context,
                                                  parameter_overrides=[Parameter('lockstep', value=lockstep)]))
    stamps = []
    node.clock_pub.publish = lambda m: stamps.append(m.clock.sec * 10**9 + m.clock.nanosec)
    node.advance(0.2)
    period = round(1e9 / per_second)      # the lockstep's first sample is at one sample period
    assert stamps == list(range(period if lockstep else 0, 200_000_000, period))

def test_clock_sensors_imu_and_truth_are_published(rig):
    g, node, io, got, valves, advance = rig
    advance(0.5)
    g.spin(0.05)
    assert len(got['clock']) >= round(0.5 / node.p['sim.clock_period']) and got['clock'][-1].clock.nanosec > 0
    assert 35 <= len(got['sensors']) <= 51                  # 100 Hz
    s = got['sensors'][-1]
    assert s.leg_id == 4 and s.supply_pressure > 2e7
    assert got['imu'] and abs(got['imu'][-1].orientation.w - 1.0) < 1e-3
    assert got['odom'][-1].header.frame_id == 'world' and got['odom'][-1].child_frame_id == 'base_link'
    assert got['force'][-1].header.frame_id == 'base_link' and got['force'][-1].wrench.force.z > 1000
    assert len(got['sink'][-1].data) == 6


@pytest.mark.parametrize('msg, text', [
    (ValveCommand(leg_id=2, voltage=[0.0, 1.0, 0.0]), 'leg_id'),
    (ValveCommand(leg_id=1, voltage=[0.0, float('nan'), 0.0]), 'not finite'),
    (ValveCommand(leg_id=1, voltage=[0.0, 6.0, 0.0]), 'beyond'),
])
def test_bad_valve_commands_are_rejected_and_the_simulation_goes_on(rig, msg, text):
    g, node, io, got, valves, advance = rig
    advance(0.05)
    valves[1].publish(msg)
    advance(1.05)
    g.spin(0.05)
    assert node.sim.voltage_now()[:3].tolist() == [0.0, 0.0, 0.0]
    assert node.sim.t == pytest.approx(1.1, abs=0.011)
    assert any(text in s.message for d in got['diag'] for s in d.status if s.name == 'mecant/simulator')


def test_a_good_valve_command_is_applied(rig):
    g, node, io, got, valves, advance = rig
    advance(0.05)
    valves[5].publish(ValveCommand(leg_id=5, voltage=[0.1, 0.2, -0.1]))
    g.spin(0.05)
    advance(0.02)
    assert node.sim.voltage_now()[12:15] == pytest.approx([0.1, 0.2, -0.1], abs=0.003)


def call(g, io, srv, name, request):
    cli = io.create_client(srv, name)
    assert g.spin_until(cli.service_is_ready, 5.0)
    fut = cli.call_async(request)
    g.executor.spin_until_future_complete(fut, timeout_sec=5.0)
    return fut.result()


def test_reset_and_events_answer_clearly(rig):
    g, node, io, got, valves, advance = rig
    advance(0.1)
    res = call(g, io, ResetSim, 'sim/reset', ResetSim.Request(scenario='nowhere', seed=1))
    assert not res.success and 'nowhere' in res.message and 'flat' in res.message
    res = call(g, io, ResetSim, 'sim/reset', ResetSim.Request(scenario='forklift', seed=2))
    assert res.success and node.sim.t == 0.0 and node.sim.scenario.name == 'forklift'
    advance(0.1)
    res = call(g, io, SimEvent, 'sim/event', SimEvent.Request(event=SimEvent.Request.RELEASE_SUPPORT, leg_id=3))
    assert not res.success and 'leg_id' in res.message
    for leg in (0, 7, 255):           # not a leg: answered, and the simulator goes on
        res = call(g, io, SimEvent, 'sim/event', SimEvent.Request(event=SimEvent.Request.RELEASE_SUPPORT, leg_id=leg))
        assert not res.success and 'leg_id' in res.message and '1..6' in res.message, res.message
    res = call(g, io, SimEvent, 'sim/event', SimEvent.Request(event=SimEvent.Request.RELEASE_SUPPORT, leg_id=2))
    assert res.success and 'fork' in res.message
    res = call(g, io, SimEvent, 'sim/event', SimEvent.Request(event=SimEvent.Request.SET_SOIL, patch='bog', value=2.0))
    assert not res.success and 'bog' in res.message
    push = SimEvent.Request(event=SimEvent.Request.PUSH, duration=0.5)
    push.force.x = 1000.0
    assert call(g, io, SimEvent, 'sim/event', push).success
    push.duration = math.nan
    assert 'duration' in call(g, io, SimEvent, 'sim/event', push).message
    res = call(g, io, SimEvent, 'sim/event', SimEvent.Request(event=9))
    assert not res.success and 'unknown event' in res.message

"""The body controller node in-process under simulated time."""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import Imu
from visualization_msgs.msg import MarkerArray

from mecant_bringup.testing import sim_time_overrides
from mecant_body_ctrl.node import BodyControllerNode
from mecant_config import kinematics as K
from mecant_config import params
from mecant_msgs.msg import ForceDistribution, LegCommand, LegState
from mecant_msgs.srv import SetAltitude, SetDistributionMethod

P = params.load()
FEET = np.asarray(P['machine.nominal_feet']).reshape(6, 3)
HIPS = np.asarray(P['machine.hip_positions']).reshape(6, 3)


@pytest.fixture
def rig(mecant_nodes):
    graph = mecant_nodes
    body = graph.add(BodyControllerNode(context=graph.context, parameter_overrides=sim_time_overrides()))
    io = graph.node('io')
    got = {'cmd': {}, 'wrench': [], 'diag': [], 'dist': [], 'markers': []}
    for i in range(1, 7):
        io.create_subscription(LegCommand, f'leg_{i}/command', lambda m, i=i: got['cmd'].__setitem__(i, m), 10)
    io.create_subscription(WrenchStamped, 'body/wrench_reference', got['wrench'].append, 10)
    io.create_subscription(DiagnosticArray, '/diagnostics', got['diag'].append, 10)
    io.create_subscription(ForceDistribution, 'body/distribution', got['dist'].append, 10)
    io.create_subscription(MarkerArray, 'body/force_markers', got['markers'].append, 10)
    pubs = {i: io.create_publisher(LegState, f'leg_{i}/state', 10) for i in range(1, 7)}
    imu = io.create_publisher(Imu, 'imu', 10)

    def feed(skip=(), bad_id=None, accel=None):
        stamp = io.get_clock().now().to_msg()
        for i in range(1, 7):
            if i in skip:
                continue
            m = LegState(leg_id=bad_id if i == bad_id else i, contact=True)
            m.header.stamp = stamp
            m.foot_position.x, m.foot_position.y, m.foot_position.z = FEET[i - 1]
            m.joint_position = K.inverse(FEET[i - 1] - HIPS[i - 1])
            if i == bad_id:
                m.leg_id = 9
            pubs[i].publish(m)
        msg = Imu()
        msg.header.stamp = stamp
        msg.orientation.w = 1.0
        if accel is not None:
            msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = accel
        imu.publish(msg)
    return graph, body, io, got, feed


def run(graph, feed, seconds, **kw):
    for _ in range(int(seconds / 0.01)):
        feed(**kw)
        graph.advance(0.01, step=0.01)


def test_commands_carry_the_weight_and_wrench_is_published(rig):
    graph, body, io, got, feed = rig
    run(graph, feed, 0.5)
    assert len(got['cmd']) == 6 and got['wrench']
    total = sum(c.force.z for c in got['cmd'].values())
    assert total == pytest.approx(1223 * 9.81, rel=0.02)
    assert got['wrench'][-1].wrench.force.z == pytest.approx(1223 * 9.81, rel=0.02)
    values = {v.key: v.value for v in got['diag'][-1].status[0].values}
    assert values['sinkage_mm'] == '1: 0, 2: 0, 3: 0, 4: 0, 5: 0, 6: 0'   # feet standing still


def test_force_markers_draw_each_supporting_foot_s_order_and_the_resultant(rig):
    graph, body, io, got, feed = rig
    run(graph, feed, 0.3)
    run(graph, feed, 0.3, skip=(3,))          # leg 3 silent: five legs carry the body
    assert got['markers'] and got['dist']
    for markers in (got['markers'][2], got['markers'][-1]):
        dist = next(d for d in reversed(got['dist']) if d.header.stamp == markers.markers[0].header.stamp)
        arrows = {(m.ns, m.id): m for m in markers.markers}
        assert set(arrows) == {('leg_forces', i) for i in dist.leg_ids} | {('resultant', 0)}
        for i, f in zip(dist.leg_ids, dist.forces):
            start, end = arrows['leg_forces', i].points
            foot = FEET[i - 1]
            assert [start.x, start.y, start.z] == pytest.approx(foot, abs=1e-9)
            assert [end.x - start.x, end.y - start.y, end.z - start.z] == pytest.approx(
                [f.x / 5000, f.y / 5000, f.z / 5000], abs=1e-9)        # 1 m per 5 kN
        origin, tip = arrows['resultant', 0].points
        a = dist.wrench_achieved.force
        assert (origin.x, origin.y, origin.z) == (0.0, 0.0, 0.0)
        assert [tip.x, tip.y, tip.z] == pytest.approx([a.x / 5000, a.y / 5000, a.z / 5000], abs=1e-9)
    assert len(got['markers'][-1].markers) == 6 and len(got['markers'][2].markers) == 7


def test_silent_leg_is_dropped_and_bad_leg_id_reported(rig):
    graph, body, io, got, feed = rig
    run(graph, feed, 0.3)
    run(graph, feed, 0.3, skip=(3,))
    run(graph, feed, 0.15, skip=(3,), bad_id=6)       # leg 6's last good state goes stale
    got['cmd'].clear()
    cleared = graph.now
    # commands computed before the clear may still be in the executor's queue under load: skip them,
    # and on a slow machine wait (in simulated time) until every leg has had a newer one
    for _ in range(10):
        run(graph, feed, 0.2, skip=(3,), bad_id=6)
        fresh = {i: c for i, c in got['cmd'].items() if c.header.stamp.sec + c.header.stamp.nanosec * 1e-9 > cleared}
        if len(fresh) == 6:
            break
    assert fresh[3].mode == fresh[6].mode == LegCommand.MODE_IDLE        # out of the support: told to hold
    carrying = {i: c for i, c in fresh.items() if c.mode != LegCommand.MODE_IDLE}
    assert set(carrying) == {1, 2, 4, 5}, [s.message for d in got['diag'][-3:] for s in d.status]
    total = sum(c.force.z for c in carrying.values())
    assert total == pytest.approx(1223 * 9.81, rel=0.02)
    assert any('leg_id 9' in s.message for d in got['diag'] for s in d.status)


def test_a_non_finite_acceleration_is_refused_and_named(rig):
    graph, body, io, got, feed = rig
    run(graph, feed, 0.3)
    run(graph, feed, 0.2, accel=(float('nan'), 0.0, 9.81))
    got['cmd'].clear()
    run(graph, feed, 1.2, accel=(0.0, 0.0, 9.81))                     # good samples again: carried on
    assert any('linear_acceleration is not finite' in s.message for d in got['diag'] for s in d.status)
    assert len(got['cmd']) == 6 and all(c.mode != LegCommand.MODE_IDLE for c in got['cmd'].values())


def test_services_refuse_bad_values(rig):
    graph, body, io, got, feed = rig
    cli = io.create_client(SetAltitude, 'body/set_altitude')
    assert graph.spin_until(cli.service_is_ready, 5.0)
    fut = cli.call_async(SetAltitude.Request(altitude=2.5))
    graph.executor.spin_until_future_complete(fut, timeout_sec=5.0)
    assert not fut.result().success and 'altitude reference 2.5' in fut.result().message
    cli2 = io.create_client(SetDistributionMethod, 'body/set_distribution_method')
    assert graph.spin_until(cli2.service_is_ready, 5.0)
    fut = cli2.call_async(SetDistributionMethod.Request(method=2, plane=0))
    graph.executor.spin_until_future_complete(fut, timeout_sec=5.0)
    assert fut.result().success and body.core.method == 'qp'
    fut = cli2.call_async(SetDistributionMethod.Request(method=7, plane=0))
    graph.executor.spin_until_future_complete(fut, timeout_sec=5.0)
    assert not fut.result().success and 'unknown distribution method' in fut.result().message

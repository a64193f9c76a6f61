"""Every mecant_msgs message and service round-trips through real DDS, in-process,
and one message crosses between two OS processes."""
import sys
import textwrap

import numpy as np
import pytest
from geometry_msgs.msg import Vector3
from rclpy.qos import QoSProfile

from mecant_msgs import msg as M
from mecant_msgs import srv as S


def _filled(cls):
    """A message with non-default values in every top-level field."""
    m = cls()
    for name, kind in m.get_fields_and_field_types().items():
        v = getattr(m, name)
        if name == 'header':
            v.frame_id = 'base_link'
            v.stamp.sec = 7
        elif kind.startswith('uint8['):
            setattr(m, name, [1, 4, 5] if kind == 'uint8[]' else [1] * int(kind[6:-1]))
        elif kind in ('uint8', 'uint32'):
            setattr(m, name, 2)
        elif kind == 'float64':
            setattr(m, name, 1.5)
        elif kind.startswith('float64['):
            setattr(m, name, np.array([1.0, -2.0, 3.5]))
        elif kind == 'bool':
            setattr(m, name, True)
        elif kind.startswith('boolean['):
            setattr(m, name, [True, False, True])
        elif kind == 'string':
            setattr(m, name, 'soft_patch')
        elif kind.startswith('sequence<geometry_msgs/Vector3'):
            setattr(m, name, [Vector3(x=1.0, y=2.0, z=3.0)] * 3)
        elif hasattr(v, 'x'):
            v.x = 0.25
    return m


MESSAGES = [M.LegSensors, M.ValveCommand, M.LegCommand, M.LegState, M.ForceDistribution, M.BodyState]
SERVICES = [S.SetBodyMode, S.SetAltitude, S.SetDistributionMethod, S.ResetSim, S.SimEvent]


@pytest.mark.parametrize('cls', MESSAGES, ids=lambda c: c.__name__)
def test_message_round_trip(mecant_nodes, cls):
    graph = mecant_nodes
    node = graph.node('rt_' + cls.__name__.lower())
    got = []
    node.create_subscription(cls, 'rt', got.append, QoSProfile(depth=10))
    pub = node.create_publisher(cls, 'rt', QoSProfile(depth=10))
    sent = _filled(cls)
    assert graph.spin_until(lambda: pub.get_subscription_count() > 0, 5.0)
    pub.publish(sent)
    assert graph.spin_until(lambda: got, 5.0), f'{cls.__name__} never arrived'
    assert got[0] == sent


@pytest.mark.parametrize('cls', SERVICES, ids=lambda c: c.__name__)
def test_service_round_trip(mecant_nodes, cls):
    graph = mecant_nodes
    node = graph.node('srv_' + cls.__name__.lower())

    def handle(request, response):
        response.success = True
        response.message = f'got {request!r}'
        return response

    node.create_service(cls, 'svc', handle)
    client = node.create_client(cls, 'svc')
    assert graph.spin_until(client.service_is_ready, 5.0)
    request = _filled(cls.Request)
    future = client.call_async(request)
    graph.executor.spin_until_future_complete(future, timeout_sec=5.0)
    assert future.done() and future.result().success
    assert repr(request) in future.result().message


def test_constants_are_named():
    assert M.LegCommand.MODE_SUPPORT == 1 and M.LegCommand.MODE_POSITION == 3
    assert M.ForceDistribution.PLANE_FORCE_NORMAL == 2
    assert M.BodyState.MODE_UTILITY == 2
    assert len(M.LegSensors().position) == 3  # fixed-size: three actuators per leg


PUBLISHER = textwrap.dedent('''
    import rclpy, time
    from rclpy.node import Node
    from mecant_msgs.msg import LegSensors
    rclpy.init()
    node = Node('remote_leg_sensors')
    pub = node.create_publisher(LegSensors, 'leg_3/sensors', 10)
    msg = LegSensors(leg_id=3, supply_pressure=26.5e6)
    msg.pressure_a[1] = 9.1e6
    try:
        while rclpy.ok():
            pub.publish(msg)
            rclpy.spin_once(node, timeout_sec=0.05)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
''')


def test_message_between_two_processes(mecant_processes):
    processes = mecant_processes
    """A mecant_msgs message crosses between OS processes over DDS on loopback."""
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node

    processes.start('publisher', [sys.executable, '-c', PUBLISHER])
    ctx = Context()
    rclpy.init(context=ctx, domain_id=processes.domain_id)
    try:
        node = Node('listener', context=ctx)
        got = []
        node.create_subscription(M.LegSensors, 'leg_3/sensors', got.append, 10)
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        import time
        end = time.monotonic() + 20.0
        while not got and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.1)
        assert got, 'no LegSensors from the other process within 20 s'
        assert got[0].leg_id == 3 and got[0].pressure_a[1] == pytest.approx(9.1e6)
        node.destroy_node()
        ex.shutdown()
    finally:
        rclpy.try_shutdown(context=ctx)

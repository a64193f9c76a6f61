"""The deterministic lockstep: a run is a function of its run file, seed and parameters.

Offline, in one process and with one process per node the truth digest of
the same short run is the same, and a different seed or transport delay
gives another one (the digest is not blind).
"""
from mecant_bringup.digest import offline_digest
from mecant_bringup.graph import record_run
from mecant_bringup.processes import record_processes
from mecant_bringup.runs import load_run

RUN = load_run('support_release')      # a lift through body/lift_legs at 0.3 s: the driver's services too
DURATION = 1.0
DELAYED = {'transport.sensor_delay': 0.01, 'transport.sensor_jitter': 0.004, 'transport.valve_delay': 0.01,
           'transport.state_delay': 0.01, 'transport.state_jitter': 0.01, 'transport.command_delay': 0.01,
           'transport.command_jitter': 0.01}


def test_same_digest_offline_in_one_process_twice_and_in_processes():
    offline = offline_digest(RUN, DURATION, seed=3)
    first = record_run(RUN, None, DURATION, seed=3)
    second = record_run(RUN, None, DURATION, seed=3)
    processes = record_processes(RUN, None, DURATION, seed=3)
    assert first[1] == second[1] == processes[1], (first[1], processes[1])   # the lift was answered alike
    assert any('lift: ok' in line for line in first[1]), first[1]
    assert offline == first[2] == second[2] == processes[2]


def test_transport_delays_are_the_same_computation_offline_and_in_the_graph():
    delayed = offline_digest(RUN, DURATION, seed=3, overrides=DELAYED)
    assert delayed == record_run(RUN, None, DURATION, seed=3, overrides=DELAYED)[2]
    assert delayed != offline_digest(RUN, DURATION, seed=3)
    assert offline_digest(RUN, DURATION, seed=4) != offline_digest(RUN, DURATION, seed=3)

"""The MECANT I pytest plugin (registered as ``mecant`` through the ``pytest11`` entry point).

Fixtures:

* ``mecant_graph`` — a :class:`mecant_bringup.testing.Machine` (the whole graph in this
  process), configured by the test's ``@pytest.mark.mecant_run(RUN, seed=..., overrides=...,
  scenario=..., processes=...)`` marker; it records a bag. When the test fails the report names
  the simulated time, the last body state and the bag, which is kept; otherwise the bag is deleted.
* ``mecant_params`` — the machine parameters (``mecant1.yaml``, with the marker's overrides).
* ``mecant_nodes`` / ``mecant_clocked_nodes`` — a :class:`~mecant_bringup.testing.NodeGraph` with
  a ``/clock`` the test drives / without one.
* ``mecant_processes`` — a :class:`~mecant_bringup.testing.NodeProcesses`.

Every fixture leases its own DDS domain, so ``pytest -n 2`` (pytest-xdist) is safe.
"""
from __future__ import annotations

import os
import shutil

import pytest

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


def pytest_configure(config):
    config.addinivalue_line('markers', 'mecant_run(run=None, *, seed=0, overrides=None, scenario="flat", '
                            'processes=False): the run file (name or path) and settings of the mecant_graph fixture')


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    report = yield
    setattr(item, f'mecant_report_{report.when}', report)
    return report


def _marker(request) -> tuple[tuple, dict]:
    m = request.node.get_closest_marker('mecant_run')
    return (tuple(m.args), dict(m.kwargs)) if m is not None else ((), {})


@pytest.fixture
def mecant_params(request) -> dict:
    """The machine parameters, with the ``mecant_run`` marker's overrides."""
    from mecant_config import params as P
    return P.load(overrides=_marker(request)[1].get('overrides'))


@pytest.fixture
def mecant_graph(request, tmp_path):
    """The whole graph under test, as the ``mecant_run`` marker says (default: standing on flat ground)."""
    from .testing import Machine
    args, kwargs = _marker(request)
    bag = tmp_path / 'bag'
    machine = Machine(*args, bag=bag, **kwargs)
    try:
        yield machine
    finally:
        failed = getattr(request.node, 'mecant_report_call', None)
        failed = failed is not None and failed.failed
        where = machine.describe()
        machine.close()
        if failed:
            request.node.add_report_section('call', 'mecant', f'{where} (kept)')
            print(f'\nmecant: {where} (kept)')
        else:
            shutil.rmtree(bag, ignore_errors=True)


@pytest.fixture
def mecant_nodes():
    """A private context + EventsExecutor + a /clock the test drives (``advance``)."""
    from .testing import NodeGraph
    g = NodeGraph()
    try:
        yield g
    finally:
        g.close()


@pytest.fixture
def mecant_clocked_nodes():
    """A private context + EventsExecutor whose clock is a simulator's (no test /clock)."""
    from .testing import NodeGraph
    g = NodeGraph(sim_time=False)
    try:
        yield g
    finally:
        g.close()


@pytest.fixture
def mecant_processes():
    """Start nodes as OS processes on a private domain; all stopped after the test."""
    from .testing import NodeProcesses
    p = NodeProcesses()
    try:
        yield p
    finally:
        p.close()

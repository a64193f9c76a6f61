"""Shared fixtures: a private in-process graph and a multi-process runner."""
import os
import pathlib
import sys

import pytest

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
sys.path.insert(0, str(pathlib.Path(__file__).parent))

from harness import Graph, NodeProcesses  # noqa: E402


@pytest.fixture
def graph():
    """An isolated rclpy context + EventsExecutor + /clock driver, torn down after the test."""
    g = Graph()
    try:
        yield g
    finally:
        g.close()


@pytest.fixture
def processes():
    """Start nodes as OS processes on an isolated domain; all stopped after the test."""
    p = NodeProcesses()
    try:
        yield p
    finally:
        p.close()


@pytest.fixture
def sim_graph():
    """A graph whose clock is the simulator's (no test /clock publisher)."""
    g = Graph(sim_time=False)
    try:
        yield g
    finally:
        g.close()

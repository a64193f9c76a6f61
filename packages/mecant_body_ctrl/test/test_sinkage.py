"""Sinkage of the supporting feet, noticed from the legs alone (soft soil)."""
import numpy as np
import pytest

from mecant_body_ctrl.sinkage import SinkageEstimator


def cycle(est, rise, sink, loads):
    """Feet 1-4 at -0.61 below a body that has risen ``rise`` [m]; ``sink`` [m] per foot."""
    return est.update({i: -0.61 - rise - sink.get(i, 0.0) for i in loads}, loads)


def test_a_foot_loaded_past_its_peak_sinks_by_what_it_moves_beyond_the_firm_feet():
    est = SinkageEstimator(limit=0.3)
    loads = {1: 4000.0, 2: 4000.0, 3: 4000.0, 4: 500.0}
    cycle(est, 0.0, {}, loads)
    for k in range(1, 11):   # foot 4 loaded 300 N a cycle, sinking 1 cm a cycle; the body rises 2 mm
        loads = {1: 4000.0 - 100 * k, 2: 4000.0 - 100 * k, 3: 4000.0 - 100 * k, 4: 500.0 + 300 * k}
        depth = cycle(est, 0.002 * k, {4: 0.01 * k}, loads)
    assert depth[4] == pytest.approx(0.10)
    assert depth[1] == depth[2] == depth[3] == 0.0


def test_steady_loads_with_noise_count_no_sinkage():
    rng = np.random.default_rng(0)
    est = SinkageEstimator(limit=0.3)
    for _ in range(300):
        loads = {i: 4000.0 + rng.normal(0.0, 15.0) for i in (1, 2, 3, 4)}
        depth = est.update({i: -0.61 + rng.normal(0.0, 0.001) for i in loads}, loads)
    assert max(depth.values()) == 0.0


def test_the_dead_band_and_the_limit_bound_what_is_counted():
    est = SinkageEstimator(limit=0.05, deadband=0.02)
    loads = {1: 4000.0, 2: 4000.0, 3: 500.0}
    cycle(est, 0.0, {}, loads)
    depths = []
    for k in range(1, 11):
        loads = {1: 4000.0, 2: 4000.0, 3: 500.0 + 300 * k}
        depths.append(cycle(est, 0.0, {3: 0.01 * k}, loads)[3])
    assert depths[0] == 0.0                      # 1 cm: inside the dead band
    assert depths[3] == pytest.approx(0.02)      # 4 cm less the dead band
    assert depths[-1] == pytest.approx(0.03)     # the limit (5 cm) less the dead band


def test_a_landed_foot_starts_at_the_surface_and_a_lifted_one_is_forgotten():
    est = SinkageEstimator(limit=0.3)
    loads = {1: 4000.0, 2: 4000.0, 3: 500.0}
    cycle(est, 0.0, {}, loads)
    depth = cycle(est, 0.0, {3: 0.05}, {1: 4000.0, 2: 4000.0, 3: 2000.0})
    assert depth[3] == pytest.approx(0.05)
    assert 3 not in cycle(est, 0.0, {}, {1: 4000.0, 2: 4000.0})
    depth = cycle(est, 0.0, {3: 0.2}, {1: 4000.0, 2: 4000.0, 3: 300.0})   # lands again, lower
    assert depth[3] == 0.0


def test_feet_that_all_yield_at_once_are_not_counted():
    """The common sinkage is not observable from the legs (module docstring)."""
    est = SinkageEstimator(limit=0.3)
    cycle(est, 0.0, {}, {1: 1000.0, 2: 1000.0, 3: 1000.0})
    depth = cycle(est, 0.0, {1: 0.05, 2: 0.05, 3: 0.05}, {1: 2000.0, 2: 2000.0, 3: 2000.0})
    assert max(depth.values()) == 0.0

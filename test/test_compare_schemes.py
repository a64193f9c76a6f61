"""scripts/compare_schemes.py: its tables (the runs themselves are test_walking's)."""
import importlib.util
import pathlib

spec = importlib.util.spec_from_file_location(
    'compare_schemes', pathlib.Path(__file__).parents[1] / 'scripts' / 'compare_schemes.py')
cs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cs)


def figures(slip, speed, pitch=0.3):
    return {'max_slip_ratio': slip, 'max_attitude': 1.0, 'rms_pitch': pitch, 'speed': speed, 'rms_roll': 0.2,
            'energy': 5e4, 'interaction_force': 100.0}


def test_the_spread_over_seeds_gives_range_and_median_per_run_and_scheme():
    text = cs.spread_table({('walk_soft', 'support'): [figures(0.31, 0.094), figures(0.54, 0.092),
                                                       figures(0.40, 0.093)]}, [0, 1, 2])
    assert 'Over seeds 0, 1, 2' in text
    row = next(line for line in text.splitlines() if line.startswith('| walk_soft | support |'))
    assert '0.31-0.54 (0.40)' in row and '0.092-0.094 (0.093)' in row


def test_the_table_gives_the_force_schemes_as_ratios_of_the_baseline():
    text = cs.table({('walk_soft', 'support'): figures(0.3, 0.09, pitch=0.3),
                     ('walk_soft', 'position'): figures(0.9, 0.01, pitch=4.5)})
    assert '| walk_soft | support |' in text and '| walk_soft | position |' in text
    assert 'walk_soft, support / position: rms_roll 1.00, rms_pitch 0.07, energy 1.00, interaction_force 1.00' in text

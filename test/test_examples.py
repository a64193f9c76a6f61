"""The user-style example test passes from an empty directory outside the repository, with only
the virtual env activated (the mecant pytest plugin comes with the installed packages)."""
import os
import pathlib
import shutil
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]


def test_the_example_passes_copied_into_an_empty_directory(tmp_path):
    shutil.copy(REPO / 'examples' / 'test_my_controller.py', tmp_path)
    venv = pathlib.Path(sys.prefix)
    env = {'HOME': os.environ.get('HOME', str(tmp_path)), 'PATH': '/usr/bin:/bin'}   # nothing of this shell's
    cmd = f'source "{venv}/bin/activate" && python -m pytest -q -p no:cacheprovider test_my_controller.py'
    out = subprocess.run(['bash', '-c', cmd], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=280)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    assert '1 passed' in out.stdout


FAILING = '''
import pytest


@pytest.mark.mecant_run(scenario='flat', seed=2)
def test_standing_machine_is_not_five_metres_high(mecant_graph):
    mecant_graph.advance(0.5)
    assert mecant_graph.body_state.altitude > 5.0


def test_a_passing_test_leaves_no_bag(mecant_graph):
    mecant_graph.advance(0.2)
'''


def test_a_failing_user_test_names_the_time_and_body_state_and_keeps_its_bag(tmp_path):
    (tmp_path / 'test_user.py').write_text(FAILING)
    base = tmp_path / 'base'
    out = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', f'--basetemp={base}',
                          'test_user.py'], cwd=tmp_path, capture_output=True, text=True, timeout=280)
    assert '1 failed, 1 passed' in out.stdout, out.stdout[-3000:]
    assert 'mecant: sim time 0.500 s; body: mode 0, altitude' in out.stdout
    kept = [p for p in base.rglob('bag') if p.is_dir()]
    assert len(kept) == 1 and 'standing_machine' in str(kept[0]) and (kept[0] / 'metadata.yaml').exists()

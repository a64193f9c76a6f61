"""Every package's package.xml declares what its modules import (rosdep keys)."""
import ast
import pathlib
import re
import sys

import pytest

PACKAGES = pathlib.Path(__file__).resolve().parents[1] / 'packages'
PYTHON = ['mecant_config', 'mecant_leg_ctrl', 'mecant_body_ctrl', 'mecant_sim', 'mecant_bringup']
#: import name -> rosdep key, for what is not a ROS package of the same name
KEYS = {'numpy': 'python3-numpy', 'yaml': 'python3-yaml', 'scipy': 'python3-scipy', 'osqp': 'python3-osqp-pip',
        'numba': 'python3-numba', 'pybullet': 'python3-pybullet-pip', 'rosbags': 'python3-rosbags-pip',
        'matplotlib': 'python3-matplotlib', 'pytest': 'python3-pytest', 'zstandard': 'python3-zstandard',
        'foxglove': 'python3-foxglove-sdk-pip', 'websockets': 'python3-websockets'}
NOT_A_DEPENDENCY = {'pybullet_data', 'pybullet_utils'}          # come with pybullet


def imports(package: str) -> set[str]:
    names = set()
    for path in (PACKAGES / package / package).rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name.split('.')[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split('.')[0])
    return names - set(sys.stdlib_module_names) - {package} - NOT_A_DEPENDENCY


@pytest.mark.parametrize('package', PYTHON)
def test_package_xml_declares_every_import(package):
    xml = (PACKAGES / package / 'package.xml').read_text()
    declared = set(re.findall(r'<(?:exec_)?depend>([^<]+)</(?:exec_)?depend>', xml))
    missing = sorted(KEYS.get(name, name) for name in imports(package) if KEYS.get(name, name) not in declared)
    assert not missing, f'{package}/package.xml lacks {missing}'


def test_reading_a_bag_needs_no_rclpy():
    """scripts/plot_bag.py and the metrics run where only the bag is (no ROS 2 installed)."""
    import subprocess
    code = 'import sys, mecant_bringup.analysis; sys.exit("rclpy" in sys.modules)'
    assert subprocess.run([sys.executable, '-c', code]).returncode == 0, 'mecant_bringup.analysis imports rclpy'


@pytest.mark.parametrize('package', PYTHON)
def test_every_exported_name_exists(package):
    import importlib
    for path in sorted((PACKAGES / package / package).glob('*.py')):
        module = importlib.import_module(f'{package}.{path.stem}') if path.stem != '__init__' else None
        for name in getattr(module, '__all__', []):
            assert hasattr(module, name), f'{package}.{path.stem}.__all__ names {name!r}, which it lacks'

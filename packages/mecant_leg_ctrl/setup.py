"""ament_python package mecant_leg_ctrl; the version is read from package.xml (one place)."""
import re

from setuptools import find_packages, setup

package_name = 'mecant_leg_ctrl'
version = re.search(r'<version>([^<]+)</version>', open('package.xml').read()).group(1)

setup(
    name=package_name,
    version=version,
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='MECANT I force-control developers',
    maintainer_email='mecant@example.org',
    description=re.search(r'<description>([^<]+)</description>', open('package.xml').read()).group(1),
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'leg_controller = mecant_leg_ctrl.node:main',
        ],
    },
)

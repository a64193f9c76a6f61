#!/usr/bin/env python3
"""Point the ROS 2 wheels' exported CMake files at this interpreter.

The PyPI wheels of ROS 2 Jazzy were built in a manylinux image; their
``share/**/*.cmake`` name that image's Python include dir and numpy include
dir (DESIGN §2). Building a message package that depends on std_msgs fails
until both are replaced. Idempotent: a marker file records the replacement.
Fails loudly when neither the old strings nor the marker are found.
"""
import pathlib
import sys
import sysconfig

import numpy

OLD_PY = '/opt/python/cp311-cp311/include/python3.11'
OLD_NP = '/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include'


def main(prefix: str) -> int:
    share = pathlib.Path(prefix) / 'share'
    marker = share / '.mecant_cmake_paths_fixed'
    new_py = sysconfig.get_paths()['include']
    new_np = numpy.get_include()
    if marker.exists() and marker.read_text() == f'{new_py}\n{new_np}\n':
        return 0
    changed = 0
    for path in share.rglob('*.cmake'):
        text = path.read_text(errors='surrogateescape')
        if OLD_PY in text or OLD_NP in text:
            # The numpy path contains the Python prefix; replace it first.
            path.write_text(text.replace(OLD_NP, new_np).replace(OLD_PY, new_py),
                            errors='surrogateescape')
            changed += 1
    if changed == 0:
        print(f'fix_cmake_paths: no CMake file under {share} names {OLD_PY!r}; '
              'the ROS wheels changed — update tools/fix_cmake_paths.py', file=sys.stderr)
        return 1
    marker.write_text(f'{new_py}\n{new_np}\n')
    print(f'fix_cmake_paths: {changed} CMake files now use {new_py} and {new_np}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else sys.prefix))

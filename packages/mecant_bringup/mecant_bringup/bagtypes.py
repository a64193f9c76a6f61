"""The message types of a MECANT I bag for the ``rosbags`` reader and writer (no rclpy): ROS 2 Jazzy's
types and ``mecant_msgs``, from its installed (or source) ``.msg`` files."""
from __future__ import annotations

import pathlib

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

__all__ = ['typestore']

_TYPESTORE = None


def typestore():
    """The ROS 2 Jazzy typestore with mecant_msgs added (from its installed .msg files)."""
    global _TYPESTORE
    if _TYPESTORE is None:
        store = get_typestore(Stores.ROS2_JAZZY)
        try:
            from ament_index_python.packages import get_package_share_directory
            share = pathlib.Path(get_package_share_directory('mecant_msgs')) / 'msg'
        except Exception:   # source tree fallback
            share = pathlib.Path(__file__).resolve().parents[2] / 'mecant_msgs' / 'msg'
        types = {}
        for f in sorted(share.glob('*.msg')):
            types.update(get_types_from_msg(f.read_text(), f'mecant_msgs/msg/{f.stem}'))
        store.register(types)
        _TYPESTORE = store
    return _TYPESTORE

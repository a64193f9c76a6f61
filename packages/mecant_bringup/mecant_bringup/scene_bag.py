"""The live view's scene for a recorded bag, and a still of it for documents.

:func:`scene_from_bag` replays a bag's state topics into a
:class:`~mecant_bringup.scene.MachineView` and writes what the live bridge
would have published (``/scene``, ``/tf``, ``/view/attitude``, ``/view/feet``)
into an MCAP file to open beside the bag in Foxglove; :func:`render` draws the
machine from above and from the side with matplotlib. No rclpy.
"""
from __future__ import annotations

import numpy as np

from .scene import BLUE, FORCE_SCALE, GREEN, RED, STATE_TOPICS, MachineView, update_from, view_channels

__all__ = ['scene_from_bag', 'render']



def scene_from_bag(bag, out, p: dict, period: float = 0.1, still_at: float | None = None, still=None) -> int:
    """Write the live view's ``/scene``, ``/tf``, ``/view/attitude`` and ``/view/feet`` for a recorded
    bag into the MCAP file ``out`` (open it in Foxglove beside the bag), every ``period`` s of its
    time; the terrain is the scenario the simulator's diagnostics name. With ``still`` (a PNG path)
    :func:`render` draws the scene at ``still_at`` s (default: the end). Returns the scenes written."""
    import json
    import pathlib

    import foxglove
    from rosbags.rosbag2 import Reader

    from mecant_sim.scenario import ScenarioError, load_scenario

    from .bagtypes import typestore
    store = typestore()
    view = MachineView(p)
    ctx = foxglove.Context()
    out = pathlib.Path(out)
    if out.exists():
        out.unlink()
    written, next_t, terrain_due = 0, None, True
    with foxglove.open_mcap(str(out), context=ctx):
        scene_ch, tf_ch, plot_ch = view_channels(ctx)
        with Reader(pathlib.Path(bag)) as reader:
            wanted = [c for c in reader.connections if c.topic in STATE_TOPICS or c.topic == '/diagnostics']
            for conn, stamp, raw in reader.messages(connections=wanted):
                topic = conn.topic
                if topic == '/diagnostics' and view.terrain is None:
                    m = store.deserialize_cdr(raw, conn.msgtype)
                    for st in m.status:
                        for kv in st.values:
                            if kv.key == 'scenario':
                                try:
                                    view.terrain = load_scenario(kv.value).terrain
                                except ScenarioError:
                                    pass
                    continue
                m = store.deserialize_cdr(raw, conn.msgtype)
                update_from(view, topic, m)
                next_t = stamp if next_t is None else next_t
                if stamp >= next_t and view.heard_truth:
                    scene_ch.log(view.scene(stamp, terrain=terrain_due and view.terrain is not None), log_time=stamp)
                    terrain_due = terrain_due and view.terrain is None
                    tf_ch.log(view.frames(stamp), log_time=stamp)
                    for t, record in view.plots().items():
                        plot_ch[t].log(json.dumps(record), log_time=stamp)
                    written += 1
                    next_t = stamp + int(period * 1e9)
                    if still is not None and still_at is not None and stamp >= still_at * 1e9:
                        render(view, still, f'{pathlib.Path(bag).name} at {stamp * 1e-9:.1f} s')
                        still = None
    if still is not None:
        render(view, still, f'{pathlib.Path(bag).name}, end')
    return written


def render(view: MachineView, path, title: str = '') -> None:
    """A still of the scene's machine entities (body, legs, foot forces, support polygon, centre of
    gravity) from above and from the side, body frame, drawn with matplotlib: what the 3D panel
    shows, for documents."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={'width_ratios': [1.1, 1.4]})
    h = view.size / 2
    for ax, (a, b), name in ((axes[0], (0, 1), 'from above'), (axes[1], (0, 2), 'from the side (y = 0 plane)')):
        ax.add_patch(plt.Rectangle((-h[a], -h[b]), 2 * h[a], 2 * h[b], fill=False, color='0.4'))
        loop = view.support_loop()
        if b == 1 and len(loop):
            ax.plot(*np.vstack([loop, loop[:1]])[:, :2].T, color=GREEN[:3], lw=1.2, ls='--', label='support polygon')
            ax.plot(view.cg[0], view.cg[1], 'o', color=RED[:3], label='centre of gravity')
        for i in range(1, 7):
            pts = view.leg_points(i)
            if pts is None:
                continue
            v = view.legs[i]
            ax.plot(pts[:, a], pts[:, b], color=view.colour(i)[:3], lw=2.5, alpha=0.8)
            ax.annotate(str(i), (pts[-1, a], pts[-1, b]), textcoords='offset points', xytext=(4, 4), fontsize=8)
            if np.linalg.norm(v.force) > 50.0:
                f = v.force * FORCE_SCALE
                ax.arrow(v.foot[a], v.foot[b], f[a], f[b], color=BLUE[:3], width=0.015, length_includes_head=True,
                         zorder=3, alpha=0.85)
        ax.set_aspect('equal')
        ax.set_xlabel('x [m]')
        ax.set_ylabel('y [m]' if b == 1 else 'z [m]')
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc='lower left')
    fig.suptitle(title + ': legs green supporting, orange in the air; foot forces blue, 1 m per 5 kN', fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)

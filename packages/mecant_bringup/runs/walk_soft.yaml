# Walking (body mode "walk") from the joystick's velocity references,
# dead-man held for 56 s, then released: the machine stops with six feet down.
# The scheme is body_control.leg_mode (support | decomposed | position) and
# the gait gait.kind; scripts/compare_schemes.py runs all three schemes.
name: walk_soft
description: "walking: plastic soil with bog patches of differing softness"
scenario: soft_path
duration: 60.0
settle: 2.0
mode: walk
joy:
  - {t: 2.0, axes: [0.0, 0.333, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 58.0, axes: [0.0, 0.0, 0.0, 0.0], buttons: [0, 0, 0, 0, 0]}
metrics: [walking, slip_ratio]

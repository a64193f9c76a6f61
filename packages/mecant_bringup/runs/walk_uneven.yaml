# Walking (body mode "walk") from the joystick's velocity references,
# dead-man held for 56 s, then released: the machine stops with six feet down.
# The scheme is body_control.leg_mode (support | decomposed | position) and
# the gait gait.kind; scripts/compare_schemes.py runs all three schemes.
name: walk_uneven
description: "walking: heightfield of +-6 cm bumps, 0.13 m/s asked (the speed test: at least 0.1 m/s achieved)"
scenario: uneven
duration: 60.0
settle: 2.0
mode: walk
joy:
  - {t: 2.0, axes: [0.0, 0.433, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 58.0, axes: [0.0, 0.0, 0.0, 0.0], buttons: [0, 0, 0, 0, 0]}
metrics: [walking, walk_speed]

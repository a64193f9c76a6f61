# Force-based body motion from velocity references without stepping: sway
# forward and back and turn a little, within the feet's reach (joystick).
name: motion
description: body sway and turn from joystick velocity references, no stepping
scenario: flat
duration: 10.0
settle: 2.0
mode: motion
joy:
  - {t: 2.0, axes: [0.0, 0.5, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 3.0, axes: [0.0, -0.5, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 5.0, axes: [0.0, 0.5, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 6.0, axes: [0.0, 0.0, 0.0, 0.3], buttons: [0, 0, 0, 0, 1]}
  - {t: 7.0, axes: [0.0, 0.0, 0.0, 0.0], buttons: [0, 0, 0, 0, 0]}
metrics: [attitude_hold]

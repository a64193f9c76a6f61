# Fig. 15: pull a sledge with a force set from the joystick in utility mode,
# dead-man held; released at the end.
name: utility_pull
description: utility pulling of a 600 kg sledge from the joystick, dead-man held then released
scenario: sledge
duration: 10.0
settle: 2.0
mode: utility
joy:
  - {t: 2.0, axes: [0.0, 0.6, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 8.0, axes: [0.0, 0.6, 0.0, 0.0], buttons: [0, 0, 0, 0, 0]}
metrics: [utility_pull]

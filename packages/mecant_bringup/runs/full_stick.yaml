# Motion mode (no stepping) with the stick held fully forward for 8 s: the body
# moves over its fixed feet until the leading legs' feet reach the edge of
# their working volume (CWV), slows before it and stops there, level.
name: full_stick
description: full forward stick in motion mode; the body stops at the legs' reach
scenario: flat
duration: 12.0
settle: 2.0
mode: motion
joy:
  - {t: 2.0, axes: [0.0, 1.0, 0.0, 0.0], buttons: [0, 0, 0, 0, 1]}
  - {t: 10.0, axes: [0.0, 0.0, 0.0, 0.0], buttons: [0, 0, 0, 0, 0]}
metrics: [reach_stop]

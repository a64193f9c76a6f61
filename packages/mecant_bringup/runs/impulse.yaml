# Figs. 9-10: a constant extra lifting force for a while, then a braking force
# (applied as the operator's altitude reference steps).
name: impulse
description: lift impulse then braking (Figs. 9-10)
scenario: flat
duration: 8.0
settle: 2.0
events:
  - {t: 2.5, altitude: 0.75}
  - {t: 4.5, altitude: 0.61}
metrics: [altitude_steps]

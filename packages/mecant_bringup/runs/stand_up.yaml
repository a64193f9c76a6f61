# From lying on the floor to the nominal altitude, level.
name: stand_up
description: from the belly on the floor to 0.61 m, level
scenario: lying
duration: 10.0
settle: 0.0
events:
  - {t: 0.5, altitude: 0.61}
metrics: [stand_up]

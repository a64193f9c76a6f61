# A 0.15 m deep hole where the front-left foot will step when
# walking forward; the foot must search down and find the bottom.
name: step_hole
description: 0.15 m deep hole on the front-left foot's path
start: {altitude: 0.61, stance: standing}
patches:
  - {name: pit, kind: hole, centre: [1.3, 1.21], size: [0.7, 0.7], depth: 0.15}

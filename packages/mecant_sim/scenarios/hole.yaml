# A 0.3 m deep hole just ahead of the front-left foot: walking into it.
name: hole
description: 0.3 m deep hole ahead of the front-left foot
start: {altitude: 0.61, stance: standing}
patches:
  - {name: pit, kind: hole, centre: [1.3, 1.21], size: [0.6, 0.6], depth: 0.3}

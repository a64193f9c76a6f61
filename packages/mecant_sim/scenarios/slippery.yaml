# A low-friction patch under the middle-left foot (wet rock / ice): mu = 0.1.
name: slippery
description: middle-left foot on a mu = 0.1 patch
start: {altitude: 0.61, stance: standing}
patches:
  - {name: ice, kind: slippery, centre: [0.0, 1.21], size: [1.2, 1.0], friction: 0.1}

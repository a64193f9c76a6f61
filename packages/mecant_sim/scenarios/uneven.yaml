# Uneven ground: random bumps of +-6 cm on a 0.25 m grid (heightfield), seeded.
name: uneven
description: heightfield with +-6 cm bumps
start: {altitude: 0.66, stance: standing}
terrain:
  friction: 0.7
  heightfield: {amplitude: 0.06, size: [12.0, 12.0], step: 0.25, seed: 7}

# 6.2: leg 2 (front right) stands on a fork-lift 0.15 m above the floor; the
# SimEvent RELEASE_SUPPORT (leg_id 2) takes the fork away.
name: forklift
description: front-right foot on a releasable support 0.15 m high
start: {altitude: 0.61, stance: standing}
patches:
  - {name: fork, kind: support, centre: [0.715, -1.21], size: [0.5, 0.5], height: 0.15, leg: 2}

# The headline comparison (thesis 6.2): the three leg control schemes on five walking runs, ten
# seeds each (sensor noise, transport jitter and, on walk_uneven, the heightfield's bumps).
#   python scripts/campaign.py campaigns/schemes.yaml      -> out/campaigns/schemes/
# docs/WALKING.md's Results tables are this campaign's summary.md.
name: schemes
runs: [walk_flat, walk_soft, walk_uneven, walk_hole, walk_turn]
seeds: 10
variants:
  - {name: nominal, seeded_terrain: true}
parameters:
  - {name: support, set: {body_control.leg_mode: support}}
  - {name: decomposed, set: {body_control.leg_mode: decomposed}}
  - {name: position, set: {body_control.leg_mode: position}}

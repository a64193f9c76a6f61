# The roll loop's stiffness and damping: as configured (200 kN m/rad, 1.0 kN m s/rad) against the pair
# identify_loops.py --design chooses over the four roll plants (150 kN m/rad, 1.08 kN m s/rad), on the two
# runs that load the roll most, thirty seeds each (sensor noise and the heightfield's bumps), 0 ms per hop.
#   python scripts/campaign.py campaigns/roll_gains.yaml      -> out/campaigns/roll_gains/
# docs/CLOSED_LOOP.md ("Margins") quotes its slip ratios and attitudes.
name: roll_gains
runs: [walk_hole, walk_turn]
seeds: 30
variants:
  - {name: nominal, seeded_terrain: true}
parameters:
  - {name: configured, set: {body_control.attitude_stiffness: [200000.0, 49000.0],
                             body_control.attitude_damping: [1000.0, 2500.0]}}
  - {name: design, set: {body_control.attitude_stiffness: [150000.0, 49000.0],
                         body_control.attitude_damping: [1080.0, 2500.0]}}

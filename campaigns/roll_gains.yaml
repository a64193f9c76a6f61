# The roll loop's stiffness and damping on four supporting legs, on the two runs that load the roll most,
# thirty seeds each (sensor noise and the heightfield's bumps), 0 ms per hop:
#   configured: 150 kN m/rad on four legs, 200 kN m/rad on five and six, 1.0 kN m s/rad on every support;
#   one_pair:   200 kN m/rad and 1.0 kN m s/rad on every support;
#   design:     the pair identify_loops.py --design chose over all four roll plants (150, 1.08) on every support.
#   python scripts/campaign.py campaigns/roll_gains.yaml      -> out/campaigns/roll_gains/
# docs/CLOSED_LOOP.md ("Margins") quotes its slip ratios and attitudes.
name: roll_gains
runs: [walk_hole, walk_turn]
seeds: 30
variants:
  - {name: nominal, seeded_terrain: true}
parameters:
  - {name: configured, set: {}}
  - {name: one_pair, set: {body_control.attitude_stiffness_4: [200000.0, 49000.0],
                           body_control.attitude_damping_4: [1000.0, 2500.0]}}
  - {name: design, set: {body_control.attitude_stiffness: [150000.0, 49000.0],
                         body_control.attitude_damping: [1080.0, 2500.0],
                         body_control.attitude_stiffness_4: [150000.0, 49000.0],
                         body_control.attitude_damping_4: [1080.0, 2500.0]}}

# The thesis's 4.1.3 altitude and attitude rules alone (no added stiffness or damping) against the
# posture loops as configured, on the altitude/attitude steps and the standing-still runs.
#   python scripts/campaign.py campaigns/rules_alone.yaml      -> out/campaigns/rules_alone/
# docs/CLOSED_LOOP.md ("The rules alone") is this campaign's summary.md.
name: rules_alone
runs: [altitude_attitude, impulse]
seeds: 3
parameters:
  - {name: configured, set: {}}
  - {name: rules_alone, set: {body_control.altitude_stiffness: 0.0, body_control.altitude_damping: 0.0,
                              body_control.attitude_stiffness: [0.0, 0.0], body_control.attitude_damping: [0.0, 0.0],
                              body_control.attitude_stiffness_4: [0.0, 0.0],
                              body_control.attitude_damping_4: [0.0, 0.0]}}

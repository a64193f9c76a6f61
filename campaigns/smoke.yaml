# Two short cases: what the tests run (local pool and a Dask LocalCluster give the same table).
name: smoke
runs: [walk_flat]
seeds: [0]
duration: 4.0
parameters:
  - {name: support, set: {body_control.leg_mode: support}}
  - {name: position, set: {body_control.leg_mode: position}}

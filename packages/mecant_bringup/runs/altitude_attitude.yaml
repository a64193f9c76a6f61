# Figs. 80-83: six legs on the floor; the operator steps the altitude
# reference up and down; roll and pitch disturbances of about 5 degrees:
# a couple about the body's x axis, then one about its y axis (two opposite
# vertical pushes at the sides, then at the ends), 0.5 s each. A couple
# tilts the body without pushing it down, as the attitude drift of Fig. 81.
name: altitude_attitude
description: altitude steps and ~5 deg roll and pitch disturbances, six legs (Figs. 80-83)
scenario: flat
duration: 16.0
settle: 2.0
events:
  - {t: 2.5, altitude: 0.66}
  - {t: 5.0, altitude: 0.61}
  - {t: 7.5, push: {force: [0.0, 0.0, -5000.0], offset: [0.0, 1.0, 0.0], duration: 0.5}}
  - {t: 7.5, push: {force: [0.0, 0.0, 5000.0], offset: [0.0, -1.0, 0.0], duration: 0.5}}
  - {t: 11.0, push: {force: [0.0, 0.0, -1800.0], offset: [1.3, 0.0, 0.0], duration: 0.5}}
  - {t: 11.0, push: {force: [0.0, 0.0, 1800.0], offset: [-1.3, 0.0, 0.0], duration: 0.5}}
metrics: [attitude_recovery, altitude_steps, force_sum]

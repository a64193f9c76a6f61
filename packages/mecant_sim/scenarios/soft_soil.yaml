# Forest soil (thesis 2.3): every foot on an elasto-plastic patch; the front
# left foot on the softest bog, where its share of the weight sinks it about
# 150 mm (k_plastic = 2 kN / 0.15 m). Others sink tens of mm.
name: soft_soil
description: feet on plastic forest soil; front-left on a bog (~150 mm sinkage)
start: {altitude: 0.61, stance: standing}
# Soil strength (terrain.py: lateral grip of a sunk foot, bearing limit), est.: peat bog
# c 6 kPa, phi 20 deg, gamma 9 kN/m^3; moss over mineral soil c 10 kPa, phi 25 deg,
# gamma 8 kN/m^3; moist sand c 1 kPa, phi 35 deg, gamma 16 kN/m^3 (docs/SIMULATOR.md).
patches:
  - {name: bog, kind: soil, centre: [0.715, 1.21], size: [0.8, 0.8], k_plastic: 1.3e+4, k_elastic: 2.0e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}
  - {name: moss_front_right, kind: soil, centre: [0.715, -1.21], size: [0.8, 0.8], k_plastic: 6.0e+4, k_elastic: 6.0e+5, damping: 3.0e+3, cohesion: 1.0e+4, friction_angle: 25, unit_weight: 8.0e+3}
  - {name: moss_middle, kind: soil, centre: [0.0, 0.0], size: [0.8, 3.2], k_plastic: 6.0e+4, k_elastic: 6.0e+5, damping: 3.0e+3, cohesion: 1.0e+4, friction_angle: 25, unit_weight: 8.0e+3}
  - {name: sand_rear, kind: soil, centre: [-0.715, 0.0], size: [0.8, 3.2], k_plastic: 1.0e+5, k_elastic: 1.0e+6, damping: 3.0e+3, cohesion: 1.0e+3, friction_angle: 35, unit_weight: 1.6e+4}

# Walking on forest soil (thesis 2.3, 6.2): a 9 m strip of plastic moss with
# softer patches of differing softness along the path, alternately under the
# left and the right feet, so a position-controlled machine loses support
# on one side while a force-controlled one keeps every foot carrying.
name: soft_path
description: plastic moss strip with bog patches of differing softness along the path
start: {altitude: 0.61, stance: standing}
# Soil strength (terrain.py: lateral grip of a sunk foot, bearing limit), est.: peat bog
# c 6 kPa, phi 20 deg, gamma 9 kN/m^3; moss over mineral soil c 10 kPa, phi 25 deg,
# gamma 8 kN/m^3; moist sand c 1 kPa, phi 35 deg, gamma 16 kN/m^3 (docs/SIMULATOR.md).
patches:
  - {name: moss, kind: soil, centre: [3.5, 0.0], size: [10.0, 4.0], k_plastic: 8.0e+4, k_elastic: 8.0e+5, damping: 3.0e+3, cohesion: 1.0e+4, friction_angle: 25, unit_weight: 8.0e+3}
  - {name: bog_1, kind: soil, centre: [1.4, 1.21], size: [0.9, 0.9], k_plastic: 1.5e+4, k_elastic: 2.0e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}
  - {name: bog_2, kind: soil, centre: [2.6, -1.21], size: [0.9, 0.9], k_plastic: 2.5e+4, k_elastic: 3.0e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}
  - {name: bog_3, kind: soil, centre: [3.8, 1.21], size: [0.9, 0.9], k_plastic: 2.0e+4, k_elastic: 2.5e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}
  - {name: bog_4, kind: soil, centre: [5.0, -1.21], size: [0.9, 0.9], k_plastic: 1.5e+4, k_elastic: 2.0e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}
  - {name: bog_5, kind: soil, centre: [6.2, 1.21], size: [0.9, 0.9], k_plastic: 3.0e+4, k_elastic: 3.5e+5, damping: 3.0e+3, cohesion: 6.0e+3, friction_angle: 20, unit_weight: 9.0e+3}

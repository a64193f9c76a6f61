# Walking on forest soil (thesis 2.3, 6.2): a 9 m strip of plastic moss with
# softer patches of differing softness along the path, alternately under the
# left and the right feet, so a position-controlled machine loses support
# on one side while a force-controlled one keeps every foot carrying.
name: soft_path
description: plastic moss strip with bog patches of differing softness along the path
start: {altitude: 0.61, stance: standing}
patches:
  - {name: moss, kind: soil, centre: [3.5, 0.0], size: [10.0, 4.0], k_plastic: 8.0e+4, k_elastic: 8.0e+5, damping: 3.0e+3}
  - {name: bog_1, kind: soil, centre: [1.4, 1.21], size: [0.9, 0.9], k_plastic: 1.5e+4, k_elastic: 2.0e+5, damping: 3.0e+3}
  - {name: bog_2, kind: soil, centre: [2.6, -1.21], size: [0.9, 0.9], k_plastic: 2.5e+4, k_elastic: 3.0e+5, damping: 3.0e+3}
  - {name: bog_3, kind: soil, centre: [3.8, 1.21], size: [0.9, 0.9], k_plastic: 2.0e+4, k_elastic: 2.5e+5, damping: 3.0e+3}
  - {name: bog_4, kind: soil, centre: [5.0, -1.21], size: [0.9, 0.9], k_plastic: 1.5e+4, k_elastic: 2.0e+5, damping: 3.0e+3}
  - {name: bog_5, kind: soil, centre: [6.2, 1.21], size: [0.9, 0.9], k_plastic: 3.0e+4, k_elastic: 3.5e+5, damping: 3.0e+3}

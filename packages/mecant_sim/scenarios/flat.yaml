# Rigid flat floor: the machine standing at its nominal altitude (List 1).
name: flat
description: rigid flat floor, standing at the nominal altitude
start: {altitude: 0.61, stance: standing}
terrain: {friction: 0.7}

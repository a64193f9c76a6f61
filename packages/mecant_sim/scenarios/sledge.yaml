# Utility pulling (Fig. 15): a 600 kg sledge on a 1.5 m rope from the rear of the body.
name: sledge
description: a 600 kg sledge (mu 0.5) behind the machine on a 1.5 m rope
start: {altitude: 0.61, stance: standing}
sledge: {mass: 600.0, friction: 0.5, rope_length: 1.5, stiffness: 5.0e+4, attach: [-1.3, 0.0, 0.0]}

# The machine lying on its belly (6.2), feet lifted: the start of a stand-up.
name: lying
description: body on the floor at 0.40 m, feet in the air
start: {stance: lying}

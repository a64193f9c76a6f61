# Six feet on plastic soil, one on a much softer bog: force control keeps the
# attitude while that foot sinks.
name: soft_soil_stand
description: standing on forest soil, one foot on a bog
scenario: soft_soil
duration: 8.0
settle: 2.0
events:
  - {t: 3.0, soil: {patch: bog, value: 0.8}}   # the bog gives way a little more
metrics: [soft_soil]

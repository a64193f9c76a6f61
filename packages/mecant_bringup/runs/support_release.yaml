# 6.2: four legs support (1, 2, 4, 5; legs 3 and 6 held in the air), the
# front-right foot (leg 2) stands on a fork lift; the support is taken away.
# The three that stay (1, 4, 5) hold the centre of gravity 0.34 m inside
# their triangle, so the machine can stand on them while leg 2 searches down.
name: support_release
description: four legs supporting, fork-lift support under leg 2 released (6.2)
scenario: forklift
duration: 8.0
settle: 2.0
events:
  - {t: 0.3, lift: [3, 6]}
  - {t: 3.0, release_support: 2}
metrics: [support_release]

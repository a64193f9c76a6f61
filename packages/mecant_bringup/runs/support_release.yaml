# 6.2: the front-right foot stands on a fork lift; the support is taken away.
name: support_release
description: fork-lift support under leg 2 released (6.2)
scenario: forklift
duration: 8.0
settle: 2.0
events:
  - {t: 3.0, release_support: 2}
metrics: [support_release]

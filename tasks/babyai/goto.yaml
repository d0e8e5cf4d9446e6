key: goto
version: 0
name: GoTo
paper_task: goto
description: >-
  Go to the object the mission describes by kind and colour, among 4 random keys, balls and boxes (duplicates
  allowed: any matching object counts).
changes: >-
  The target is drawn among the placed objects; layouts are resampled until it is reachable (the paper checks
  the same with its own path finder). Keys block movement (stock minigrid).
objects:
  - {kind: any, count: 4}
exclude: [[3, 3], [4, 3]]
mission: {verb: goto, describe: [kind, color]}
variants:
  gen:
    description: 8 objects instead of 4 (same kinds, colours and room).
    objects:
      - {kind: any, count: 8}

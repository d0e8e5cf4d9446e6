key: put
version: 0
name: Put
paper_task: put
description: >-
  Put the ball next to the box: one ball and one box of random colours, not adjacent at the start. Success when
  any ball and any box are 4-adjacent, whichever was moved (the paper's check).
changes: >-
  minigrid's PutNextInstr only accepts the named object dropped next to the other; the suite checks the paper's
  symmetric condition instead (minibehavior_abil/babyai/env.py). Keys block movement (stock minigrid).
objects:
  - {kind: ball}
  - {kind: box}
exclude: [[3, 3]]
not_adjacent: true
mission: {verb: put, move: ball, fixed: box}
variants:
  gen:
    description: adds a key, an object kind never seen in Basic training.
    objects:
      - {kind: ball}
      - {kind: box}
      - {kind: key}

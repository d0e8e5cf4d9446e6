key: pickup
version: 0
name: Pickup
paper_task: pickup
description: Pick up the object the mission describes by kind and colour, among 4 random keys, balls and boxes.
changes: >-
  Only the agent's cell is excluded, so the target may start in front of the agent (as in the paper). Keys
  block movement (stock minigrid).
objects:
  - {kind: any, count: 4}
exclude: [[3, 3]]
mission: {verb: pickup, describe: [kind, color]}
variants:
  gen:
    description: 8 objects instead of 4.
    objects:
      - {kind: any, count: 8}

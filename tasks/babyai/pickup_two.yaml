key: pickup_two
version: 0
name: PickupTwo
paper_task: gen_pickup
description: >-
  Compositional training half 1 (the paper's gen_pickup): pick up the described object among 2 objects of two
  different kinds, random colours, random agent start.
objects:
  - {kind: any, count: 2}
distinct_kinds: true
agent: {random: true}
mission: {verb: pickup, describe: [kind, color]}

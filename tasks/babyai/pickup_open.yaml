key: pickup_open
version: 0
name: PickupOpen
paper_task: generalization
description: >-
  The paper's compositional split. Train on a 50/50 mixture (drawn from the seed) of its two halves: pick up
  the described object among 2 objects of different kinds (gen_pickup), and open a locked door with its key
  already in hand (gen_open); both with a random agent start. Evaluate on each half and on Basic Unlock, where
  the agent must chain the two skills itself: pick the right key up, then open its door.
changes: >-
  The unlock variant repeats tasks/babyai/unlock.yaml's Basic layout (same fields, so the same evaluation
  seeds give the same layouts) so the split can name it as a variant of this task.
mixture: [pickup, open]
mission: {verb: pickup, describe: [kind, color]}
variants:
  pickup:
    description: "half 1 (gen_pickup): 2 objects of two different kinds, random colours and start"
    objects:
      - {kind: any, count: 2}
    distinct_kinds: true
    agent: {random: true}
  open:
    description: "half 2 (gen_open): 2 locked doors of distinct colours, the goal door's key already held"
    pairs: {count: 2, keys: held_goal}
    agent: {random: true}
    mission: {verb: open, describe: [color]}
  unlock:
    description: "evaluation: Basic Unlock (2 locked door/key pairs, keys inside, random start)"
    pairs: {count: 2, keys: inside}
    agent: {random: true}
    mission: {verb: open, describe: [color]}

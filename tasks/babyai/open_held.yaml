key: open_held
version: 0
name: OpenHeld
paper_task: gen_open
description: >-
  Compositional training half 2 (the paper's gen_open): 2 locked doors of distinct colours on the outer wall;
  the agent starts anywhere already holding the goal door's key and must toggle that door.
pairs: {count: 2, keys: held_goal}
agent: {random: true}
mission: {verb: open, describe: [color]}

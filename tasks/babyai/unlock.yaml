key: unlock
version: 0
name: Unlock
paper_task: unlock
description: >-
  Open the locked door of the mission's colour: 2 locked doors of distinct colours on the outer wall, each with
  its key somewhere inside; the agent starts anywhere, facing any way. Pick the right key up, then toggle the
  door.
changes: >-
  Keys block movement in stock minigrid (the paper lets the agent walk over keys). The goal pair is drawn at
  random (the paper always takes the first, whose row is first; here row order says nothing).
pairs: {count: 2, keys: inside}
agent: {random: true}
mission: {verb: open, describe: [color]}
variants:
  gen:
    description: 3 door/key pairs instead of 2.
    pairs: {count: 3, keys: inside}

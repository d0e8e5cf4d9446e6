key: gotosingle
version: 0
name: GoToSingle
paper_task: gotosingle
description: >-
  Go to the only object in the room (a key, ball or box of any colour); the mission names its kind only.
  Basic only, as in the paper (its generator ignores the Gen flag).
changes: >-
  Success is minigrid's GoToInstr verifier (facing an object matching the description), which with one object
  equals the paper's check. Keys block movement (stock minigrid).
objects:
  - {kind: any, count: 1}
exclude: [[3, 3], [4, 3]]
mission: {verb: goto, describe: [kind]}

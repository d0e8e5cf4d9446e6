key: open
version: 0
name: Open
paper_task: open
description: >-
  Open a door of the mission's colour; 4 closed, unlocked doors on the outer wall, colours with replacement
  (any door of that colour counts), an empty interior.
changes: >-
  The doors are minigrid doors on the outer wall; an open door is never entered (the episode ends when the
  target opens, and forward into any door cell is refused, so the agent never leaves the grid).
doors: {count: 4, locked: false}
mission: {verb: open, describe: [color]}
variants:
  gen:
    description: 8 doors instead of 4.
    doors: {count: 8, locked: false}

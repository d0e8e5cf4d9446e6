key: making_tea
version: 1
description: >-
  Make tea: slice the lemon (carry the knife from the cabinet to the lemon in the refrigerator), put the teapot on
  the stove, put the tea bag into the open stove under the teapot, and switch the stove on. Everything starts inside
  closed furniture, so the cabinet, the refrigerator and the stove must be opened.
bddl: making_tea/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 150
objects: {teapot: 1, tea_bag: 1, lemon: 1, knife: 1, cabinet: 1, electric_refrigerator: 1, stove: 1}
init:
  - (inside teapot_0 cabinet_0)
  - (inside tea_bag_0 cabinet_0)
  - (inside knife_0 cabinet_0)
  - (inside lemon_0 electric_refrigerator_0)
goal: >-
  (and (sliced lemon_0) (ontop teapot_0 stove_0) (atsamelocation tea_bag_0 teapot_0)
       (toggled_on stove_0))
changes: >-
  The lemon really must be sliced now. In the original every sliceable object starts sliced (engine bug), so
  "lemon sliced" held from reset and the ABIL expert never used the knife; here the agent must take the knife out
  of the cabinet, open the refrigerator and slice the lemon while carrying the knife, which lengthens the plan
  (see max_steps below). The paper's goal without the original's impossible
  "tea bag soaked" term is used. Items inside a container fill it bottom-up, so the teapot is not necessarily at
  level 1 as in the paper. Gen: the paper writes the apple into the lemon's refrigerator cell at dim 2 without
  flagging it inside (visible and reachable while the refrigerator is closed); here it is inside the refrigerator,
  in any free cell.
  max_steps raised from 80 (the paper's MAX_STEPS) to 150: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 135 steps (mean 67.0), and the horizon is the next multiple of 10 above 1.1 x
  that worst case, so that every sampled layout can be solved in time (the paper's scripted expert kept only
  the layouts it solved, and its plan had no knife).
  Version 1: items placed inside the same container at reset use distinct cells, as in the paper's copy
  (version 0 could stack two in one cell: the tea bag and the knife in 11 to 19 of 60 layouts).
variants:
  gen:
    description: >-
      adds an apple inside the refrigerator, a second sliceable fruit never seen in training that must be left
      alone.
    objects: {apple: 1}
    init_add:
      - (inside apple_0 electric_refrigerator_0)

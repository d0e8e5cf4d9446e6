key: cleaning_up_the_kitchen_only
version: 1
description: >-
  Clean up the kitchen: put the blender on the countertop and the soap next to the sink; put the vegetable oil
  and the plate away in the two cabinets, one in each; clean the dusty second cabinet and the stained plate (a soaked
  rag scrubs, a broom or rag dusts); leave the rag in or next to the sink, and the casserole and the apple in the
  refrigerator. Soap, rag and dustpan start in the first cabinet, the plate, oil, casserole and apple in the
  refrigerator, the broom and the blender on the floor.
bddl: cleaning_up_the_kitchen_only/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 330
objects:
  {cabinet: 2, electric_refrigerator: 1, bin: 1, sink: 1, countertop: 1, soap: 1, rag: 1, dustpan: 1, broom: 1,
   blender: 1, casserole: 1, plate: 1, vegetable_oil: 1, apple: 1}
init:
  - (inside soap_0 cabinet_0)
  - (inside rag_0 cabinet_0)
  - (inside dustpan_0 cabinet_0)
  - (dusty dustpan_0)
  - (onfloor broom_0)
  - (dusty broom_0)
  - (onfloor blender_0)
  - (stained blender_0)
  - (inside casserole_0 electric_refrigerator_0)
  - (inside plate_0 electric_refrigerator_0)
  - (stained plate_0)
  - (inside vegetable_oil_0 electric_refrigerator_0)
  - (inside apple_0 electric_refrigerator_0)
  - (dusty cabinet_1)
goal: >-
  (and (ontop blender_0 countertop_0)
       (nextto soap_0 sink_0)
       (exists (?c - cabinet) (and (inside vegetable_oil_0 ?c) (not (inside plate_0 ?c))))
       (exists (?c - cabinet) (and (inside plate_0 ?c) (not (inside vegetable_oil_0 ?c))))
       (forall (?c - cabinet) (not (dusty ?c)))
       (not (stained plate_0))
       (or (inside rag_0 sink_0) (nextto rag_0 sink_0))
       (inside casserole_0 electric_refrigerator_0)
       (inside apple_0 electric_refrigerator_0))
changes: >-
  Not in the ABIL paper's copy; from the original Mini-BEHAVIOR (CleaningUpTheKitchenOnly-16x16-N2). The goal is
  the BDDL one where this engine can state it: the oil and the plate must end in different cabinets (the
  original's Python never resets a flag, so its plate check always passes and the plate may stay in the
  refrigerator); the BDDL's "floor not dusty" is dropped, as in the original, which has no floor object. The
  original makes both cabinets dusty, but its rag shares a cell with the first cabinet at reset, so that cabinet's
  dust is gone after the first state update; here the first cabinet simply starts clean (the same state after
  reset) and only the second needs a cleaning tool put in it; unlike the original the broom keeps its own dust (a
  cleaner cleans other objects at its location, not itself), which no goal term reads. Items inside a container
  use distinct cells and fill it bottom-up (level 0 here, level 1 in the original). The room is 12x12 instead of
  16x16, as the paper's copy shrank every room, and max_steps is finite (the original's 1e5 is unbounded): over
  500 seeds per variant (seeds 0-499) the knowledge expert needs at most 262 steps (mean 148.5 in base, 148.9 in
  gen), and the horizon is the next multiple of 10 above 1.1 x that worst case, as for the fifteen paper tasks.
  Version 1: max_steps 290 -> 330. Over seeds 0-499 of every variant, the 100 evaluation seeds and the demonstration seeds the minibehavior20 presets train on (learner seeds 0-2 at 1,000 demonstrations), the
  worst case is 299 steps (gen evaluation seed 1000000029, which the expert could not finish in 290; base: 288).
variants:
  gen:
    description: >-
      adds a teapot inside the second cabinet, a kitchen object never seen in training that stays where it is.
    objects: {teapot: 1}
    init_add:
      - (inside teapot_0 cabinet_1)

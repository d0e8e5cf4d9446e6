key: preparing_salad
version: 2
description: >-
  Prepare a salad on two plates. The lettuces, apples and radishes lie on the countertop, the tomatoes inside
  the closed refrigerator, the plates and the carving knife inside the closed cabinet. Slice both apples and
  both tomatoes with the knife; set the plates out on the floor and give each plate one sliced apple and one
  sliced tomato on top of it. The lettuces and radishes stay where they are.
bddl: preparing_salad/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 320
objects:
  {countertop: 1, electric_refrigerator: 1, cabinet: 1, sink: 1, lettuce: 2, apple: 2, tomato: 2, radish: 2,
   carving_knife: 1, plate: 2}
init:
  - (forall (?x - lettuce apple radish) (ontop ?x countertop_0))
  - (forall (?t - tomato) (inside ?t electric_refrigerator_0))
  - (forall (?p - plate) (inside ?p cabinet_0))
  - (inside carving_knife_0 cabinet_0)
goal: >-
  (and (forall (?a - apple) (and (sliced ?a) (exists (?p - plate) (ontop ?a ?p))))
       (forall (?p - plate) (exists (?a - apple) (ontop ?a ?p)))
       (forall (?t - tomato) (and (sliced ?t) (exists (?p - plate) (ontop ?t ?p))))
       (forall (?p - plate) (exists (?t - tomato) (ontop ?t ?p))))
changes: >-
  Not in the ABIL paper's copy; from the original Mini-BEHAVIOR (PreparingSalad-16x16-N2), which can never
  succeed: its goal helper never returns true, it tests the plate instead of the vegetable for "sliced" under a
  state key that does not exist, and even its BDDL goal (each plate carries a lettuce, a sliced apple, a sliced
  tomato and a radish) is impossible, since a cell has three levels and at most two items fit above a plate.
  Decision: fewer items per plate. The BDDL pairing (forpairs: every item of the kind on some plate, every plate
  with one) is kept for the two kinds that must be sliced, stacked on top of the plate (a plate on the floor holds
  exactly two above it); lettuce and radish are left out of the goal. So the task still asks for slicing, which
  really matters here (our sliceables start whole; the original's start sliced by an engine bug). A looser
  relation for lettuce and radish (next to the plate) was tried and dropped: four more items on the floor around
  two plates walled the plates in, and the expert failed about one layout in three. The tomatoes, plates and knife
  start inside their closed furniture, as the BDDL says (the original sets no inside flags, so they were reachable
  through the closed doors). The room is 12x12 instead of 16x16, as the paper's copy shrank every room, and
  max_steps is finite (the original's 1e5 is unbounded): over 500 seeds per variant (seeds 0-499), and also
  over the other seeds the minibehavior20 presets use (the 100 evaluation seeds; in base the demonstration seeds
  of learner seeds 0-2 at 1,000 demonstrations: 3,100 seeds in base, 600 in gen), the knowledge expert needs at
  most 285 steps (mean 159.5 in base, 160.9 in gen), and the horizon is the next multiple of 10 above 1.1 x that
  worst case, as for the fifteen paper tasks.
  Version 1: max_steps 300 -> 310. The expert no longer chooses where to open the refrigerator or cabinet from
  the cell of an item inside, which the agent cannot see (its worst case over seeds 0-499 went from 269 to 273).
  Version 2: max_steps 310 -> 320. A plate is filled before the next is set out (knowledge base): with both set
  out first, the expert found no cell next to the countertop for the second plate on base seeds 724 and 807,
  which the demonstrations of the paper preset use.
variants:
  gen:
    description: >-
      adds a lemon inside the refrigerator, a sliceable fruit never seen in training that belongs in no salad.
    objects: {lemon: 1}
    init_add:
      - (inside lemon_0 electric_refrigerator_0)

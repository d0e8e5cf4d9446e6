key: thawing_frozen_food
version: 1
description: >-
  Thaw the frozen food: the date, the olive and four fish start inside the closed refrigerator (so they are
  frozen). Take them out and lay the four fish and the olive on the floor next to the sink, and the date next to
  the first fish.
bddl: thawing_frozen_food/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 180
objects: {electric_refrigerator: 1, sink: 1, date: 1, olive: 1, fish: 4}
init:
  - (inside date_0 electric_refrigerator_0)
  - (inside olive_0 electric_refrigerator_0)
  - (forall (?f - fish) (inside ?f electric_refrigerator_0))
goal: >-
  (and (nextto date_0 fish_0)
       (forall (?f - fish) (nextto ?f sink_0))
       (nextto olive_0 sink_0))
changes: >-
  Not in the ABIL paper's copy; from the original Mini-BEHAVIOR (ThawingFrozenFood-16x16-N2). The goal is the BDDL
  one: the date must lie next to fish_0 (the BDDL's fish_1), where the original's Python accepts any fish.
  Placement bug fixed: the original writes fish_3 into the slot of fish_0 (same refrigerator cell, level 2), so
  fish_0 vanished from the grid and only 5 of 300 layouts were solvable; here the six items go into six distinct
  refrigerator cells, all inside it (frozen at reset, thawed once out: frozen is derived from being inside the
  cold source). The room is 12x12 instead of 16x16, as the paper's copy shrank every room (10x10 left too little
  floor around the sink for five items, see below), and max_steps is finite (the original's 1e5 is unbounded):
  over 500 seeds per variant (seeds 0-499) the knowledge expert needs at most 154 steps (mean 99.3 in base, 100.8
  in gen), and the horizon is the next multiple of 10 above 1.1 x that worst case, as for the fifteen paper tasks.
  Version 1: max_steps 170 -> 180. Over seeds 0-499 of every variant, the 100 evaluation seeds and the demonstration seeds the minibehavior20 presets train on (learner seeds 0-2 at 1,000 demonstrations), the
  worst case is 159 steps (base; gen 157), which left the learners less than the rule's margin.
  Items on the floor block movement, so the sampler keeps only layouts where the sink has room enough around it
  (see docs/architecture.md, section 2.2).
variants:
  gen:
    description: >-
      adds a plate on the floor, a kitchen object never seen in training that the thawed food need not touch
      (the refrigerator's six cells are taken: items inside a container use distinct cells).
    objects: {plate: 1}
    init_add:
      - (onfloor plate_0)

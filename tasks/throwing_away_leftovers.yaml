key: throwing_away_leftovers
version: 0
description: >-
  Throw every hamburger into the ashcan. Four plates stand on the countertop and the hamburgers sit on top of
  them; the 1x1 ashcan holds three. The count variants (1, 2, 3 hamburgers) form the compositional split.
bddl: throwing_away_leftovers/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 100
objects: {countertop: 1, plate: 4, hamburger: 3, ashcan: 1}
init:
  - (forall (?p - plate) (ontop ?p countertop_0))
  - (forall (?h - hamburger) (ontop ?h plate))
goal: (forall (?h - hamburger) (inside ?h ashcan_0))
changes: >-
  ABIL's symbolic mission for Throw 1 used atsamelocation instead of inside, but success (in the paper's
  evaluation and here) is the env goal, inside, for every count.
  max_steps raised from the paper's MAX_STEPS (80 for three hamburgers, Throw 1: 30, Throw 2: 60) to 100, 40
  and 70: over 6000 seeds per variant the shortest-path knowledge expert needs up to 90, 32 and 62 steps
  (means 47.1, 16.1, 31.2), and each horizon is the next multiple of 10 above 1.1 x that worst case, so that
  every sampled layout can be solved in time (the paper's scripted expert kept only the layouts it solved).
variants:
  n1:
    description: one hamburger (the paper's Throw 1, the compositional training task).
    objects: {hamburger: 1}
    max_steps: 40
  n2:
    description: two hamburgers (the paper's Throw 2, a compositional evaluation task).
    objects: {hamburger: 2}
    max_steps: 70
  gen:
    description: adds a basket on the floor, an unpickable obstacle never seen in training.
    objects: {basket: 1}
    init_add:
      - (onfloor basket_0)

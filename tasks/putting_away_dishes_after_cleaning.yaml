key: putting_away_dishes_after_cleaning
version: 0
description: >-
  Put the four plates from the countertop into the cabinet. The cabinet starts closed and must be opened; each
  cabinet cell holds at most three plates.
bddl: putting_away_dishes_after_cleaning/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 110
objects: {plate: 4, countertop: 1, cabinet: 1}
init:
  - (forall (?p - plate) (ontop ?p countertop_0))
goal: (forall (?p - plate) (inside ?p cabinet_0))
changes: >-
  max_steps raised from 100 (the paper's MAX_STEPS) to 110: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 96 steps (mean 53.1), and the horizon is the next multiple of 10 above 1.1 x
  that worst case, so that every sampled layout can be solved in time (the paper's scripted expert kept only
  the layouts it solved).
variants:
  gen:
    description: adds a hamburger on a fifth countertop cell, a food item never seen in training that stays out.
    objects: {hamburger: 1}
    init_add:
      - (ontop hamburger_0 countertop_0)

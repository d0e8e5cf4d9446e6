key: putting_away_dishes_after_cleaning
version: 0
description: >-
  Put the four plates from the countertop into the cabinet. The cabinet starts closed and must be opened; each
  cabinet cell holds at most three plates.
bddl: putting_away_dishes_after_cleaning/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 100
objects: {plate: 4, countertop: 1, cabinet: 1}
init:
  - (forall (?p - plate) (ontop ?p countertop_0))
goal: (forall (?p - plate) (inside ?p cabinet_0))
variants:
  gen:
    description: adds a hamburger on a fifth countertop cell, a food item never seen in training that stays out.
    objects: {hamburger: 1}
    init_add:
      - (ontop hamburger_0 countertop_0)

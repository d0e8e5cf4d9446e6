key: storing_food
version: 1
description: >-
  Store the food: the two oatmeals, two bags of chips, two bottles of vegetable oil and two bags of sugar stand on
  the countertop; put all eight into the cabinet, which starts closed.
bddl: storing_food/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 240
footprints: {countertop: [4, 3]}
objects: {countertop: 1, cabinet: 1, oatmeal: 2, chip: 2, vegetable_oil: 2, sugar: 2}
init:
  - (forall (?f - oatmeal chip vegetable_oil sugar) (ontop ?f countertop_0))
goal: (forall (?f - oatmeal chip vegetable_oil sugar) (inside ?f cabinet_0))
changes: >-
  Not in the ABIL paper's copy; from the original Mini-BEHAVIOR (StoringFood-16x16-N2). The goal is the BDDL and
  Python one (they agree). As in the original the countertop is resized to 4x3 for this task (a footprint override
  in this file) and the eight items stand on distinct countertop cells at level 1. The countertop's two middle
  cells can never be faced, so, as for every task, the sampler keeps only the layouts in which every item can be
  reached (here: all eight on the ten border cells). The room is 10x10 instead of 16x16, as the paper's copy
  shrank every room, and max_steps is finite (the original's 1e5 is unbounded): over 500 seeds per variant (seeds
  0-499) the knowledge expert needs at most 211 steps (mean 117.7 in base, 121.3 in gen); n1: at most 104 (mean
  57.9), horizon 120, and the horizon is the next multiple of 10 above 1.1 x the worst case over the variants with
  this horizon, as for the fifteen paper tasks.
  Version 1: n1 max_steps 120 -> 130. Over seeds 0-499 of every variant, the 100 evaluation seeds and the demonstration seeds the minibehavior20 presets train on (learner seeds 0-2 at 1,000 demonstrations), n1
  needs at most 110 steps, which left the learners less than the rule's margin (base and gen: 211, horizon kept).
variants:
  n1:
    description: one item of each kind (four to store).
    objects: {oatmeal: 1, chip: 1, vegetable_oil: 1, sugar: 1}
    max_steps: 130
  gen:
    description: >-
      adds an apple on the floor, a fresh fruit never seen in training that stays out of the cabinet.
    objects: {apple: 1}
    init_add:
      - (onfloor apple_0)

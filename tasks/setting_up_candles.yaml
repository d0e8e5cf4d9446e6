key: setting_up_candles
version: 1
description: >-
  Two rooms joined by one open door. Three candles lie in each of the two boxes in the first room; set exactly
  three candles on top of the table in the first room and exactly three on the table in the second room.
bddl: setting_up_candles/problem0
room: {size: 10, rows: 1, cols: 2}
max_steps: 270
footprints: {box: [2, 2]}
objects: {table: 2, box: 2, candle: 6}
init:
  - (inroom table_0 0)
  - (inroom table_1 1)
  - (inroom box_0 0)
  - (inroom box_1 0)
  - (inside candle_0 box_0)
  - (inside candle_1 box_0)
  - (inside candle_2 box_0)
  - (inside candle_3 box_1)
  - (inside candle_4 box_1)
  - (inside candle_5 box_1)
goal: >-
  (and (forn (3) (?c - candle) (ontop ?c table_0))
       (forn (3) (?c - candle) (ontop ?c table_1)))
changes: >-
  Not in the ABIL paper's copy; from the original Mini-BEHAVIOR (SettingUpCandles-16x16-N2). The goal is the BDDL
  one: forn 3 means exactly three candles on each table (the original's Python counts the same), written with the
  BDDL forn quantifier, which spec/logic.py grounds into "exactly n of these". A candle must stand on the table
  top (level 2); one dropped under the table does not count. The boxes are 2x2 as in the original class (the
  catalog's box is 3x3 for boxing_books_up_for_storage; this file overrides the footprint), and the three candles
  of a box lie in distinct cells of it. Placement bug fixed: the original places the furniture before it cuts the
  door, so a table or box could block the only door (14 of 300 layouts unsolvable); here the doorway and its
  neighbour cells are always kept free and every object must be reachable (see docs/architecture.md, section 2.2).
  The rooms are 10x10 instead of 16x16, as the paper's copy shrank every room, and max_steps is finite (the
  original's 1e5 is unbounded): over 500 seeds per variant (seeds 0-499) the knowledge expert needs at most 222
  steps (mean 148.3 in base, 148.2 in gen); n2: at most 150 (mean 96.0), horizon 170, and the horizon is the next
  multiple of 10 above 1.1 x that worst case, as for the fifteen paper tasks. n2 is the paper's own leftover plan
  for this task (two candles per table, data_generator.py plan_setting).
  Version 1: max_steps 250 -> 270 and n2 170 -> 180. Over seeds 0-499 of every variant, the 100 evaluation seeds and the demonstration seeds the minibehavior20 presets train on (learner seeds 0-2 at 1,000 demonstrations),
  the worst case is 241 steps (base; gen 212) and n2 159, which left the learners less than the rule's margin.
variants:
  n2:
    description: two candles per table (four candles, two in each box).
    objects: {candle: 4}
    init:
      - (inroom table_0 0)
      - (inroom table_1 1)
      - (inroom box_0 0)
      - (inroom box_1 0)
      - (inside candle_0 box_0)
      - (inside candle_1 box_0)
      - (inside candle_2 box_1)
      - (inside candle_3 box_1)
    goal: >-
      (and (forn (2) (?c - candle) (ontop ?c table_0))
           (forn (2) (?c - candle) (ontop ?c table_1)))
    max_steps: 180
  gen:
    description: >-
      adds a book on top of the table in the second room, an object never seen in training that is no candle
      (it takes one of the table's six top cells).
    objects: {book: 1}
    init_add:
      - (ontop book_0 table_1)

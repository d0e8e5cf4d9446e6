task: setting_up_candles
description: >-
  Pick-and-place loop: pick a candle that is on no table yet (nearest first, from a box) and put it on top of a
  table that does not carry its share yet (the nearest such table; the other room is reached through the door).
provenance: >-
  The pick/place nodes of the ABIL put-away tasks (trainval-put-abil-bc.py); the paper's leftover planner for
  this task (data_generator.py plan_setting) also alternates pickup_0 and drop_2. The share is read from the
  goal: exactly three candles per table (two in n2), counted with forn.
predicates:
  - (handsfree)
  - (inhand ?c - candle)
  - (ontop ?c - candle ?t - table)
nodes:
  # A table is full at three candles, or at two when the variant has four candles in all (n2); "four in all"
  # is forn 4 over a condition every candle meets.
  done: >-
    (forall (?t - table)
      (or (forn (3) (?c - candle) (ontop ?c ?t))
          (and (forn (4) (?c - candle) (or (inhand ?c) (not (inhand ?c))))
               (forn (2) (?c - candle) (ontop ?c ?t)))))
  holding: (exists (?c - candle) (inhand ?c))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: holding
    operator: pick
    args: (?c - candle)
    if: (not (exists (?t - table) (ontop ?c ?t)))
  - from: holding
    to: [free, done]
    operator: place_on
    args: (?c - candle ?t - table)
    if: >-
      (not (or (forn (3) (?x - candle) (ontop ?x ?t))
               (and (forn (4) (?x - candle) (or (inhand ?x) (not (inhand ?x))))
                    (forn (2) (?x - candle) (ontop ?x ?t)))))
    description: only onto a table that is not full yet

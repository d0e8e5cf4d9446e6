key: laying_wood_floors
version: 0
description: >-
  Lay the four plywood boards on the floor so that every board is edge-adjacent to at least one other board (two
  separate pairs suffice). The hammer and saw are irrelevant but may be in the way.
bddl: laying_wood_floors/problem0
room: {size: 16, rows: 1, cols: 1}
max_steps: 100
objects: {plywood: 4, hammer: 1, saw: 1}
init:
  - (forall (?p - plywood) (onfloor ?p))
  - (onfloor hammer_0)
  - (onfloor saw_0)
goal: >-
  (forall (?p - plywood)
    (and (onfloor ?p) (exists (?q - plywood) (nextto ?p ?q))))
changes: >-
  onfloor now means really on the floor (level 0 of a cell without furniture there), not just "not carried": a
  board stacked on another item does not count. In the original a random layout can satisfy the goal at reset
  (two pairs of boards happen to lie side by side); here, as in every task, such a layout is rejected and
  resampled, since a success for free would inflate every method's score.
variants:
  gen:
    description: adds a rag on the floor, a cleaning tool never seen in training.
    objects: {rag: 1}
    init_add:
      - (onfloor rag_0)

key: cleaning_shoes
version: 0
description: >-
  Two shoes lie on the bed, one stained and one dusty; make both clean and leave the towel on the floor. Dust
  goes with any cleaning tool at the shoe's cell, but a stain needs a soaked rag or towel, so the tool must first
  visit the switched-on sink.
bddl: cleaning_shoes/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 100
objects: {soap: 1, bed: 1, rag: 1, towel: 1, shoe: 2, sink: 1}
init:
  - (onfloor towel_0)
  - (ontop rag_0 bed_0)
  - (ontop soap_0 bed_0)
  - (forall (?s - shoe) (ontop ?s bed_0))
  - (stained shoe_0)
  - (dusty shoe_1)
goal: >-
  (and (forall (?s - shoe) (and (not (stained ?s)) (not (dusty ?s))))
       (onfloor towel_0))
changes: >-
  onfloor now means really on the floor (level 0 of a cell without furniture there); in the original it meant
  only "not carried", so the ABIL expert's solution (towel dropped into the sink) satisfied it. Here a towel in
  the sink or on the bed fails the goal: the towel starts on the floor and must end there (it may be used as a
  tool and dropped back on the floor).
variants:
  gen:
    description: adds a sock on the floor, a shoe-like object never seen in training that needs no cleaning.
    objects: {sock: 1}
    init_add:
      - (onfloor sock_0)

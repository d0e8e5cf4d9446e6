key: washing_pots_and_pans
version: 0
description: >-
  Clean the stained teapot, kettle and pan and put all three into the cabinet. The scrub brush starts soaked, so
  bringing it to each pot's cell removes the stain (the sink is optional); the cabinet starts closed.
bddl: washing_pots_and_pans/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 200
objects: {teapot: 1, kettle: 1, pan: 1, countertop: 2, sink: 1, scrub_brush: 1, soap: 1, cabinet: 1}
init:
  - (ontop teapot_0 countertop_0)
  - (ontop pan_0 countertop_0)
  - (ontop kettle_0 countertop_1)
  - (ontop scrub_brush_0 countertop_1)
  - (inside soap_0 sink_0)
  - (stained teapot_0)
  - (stained kettle_0)
  - (stained pan_0)
  - (soaked scrub_brush_0)
goal: >-
  (forall (?p - teapot kettle pan)
    (and (not (stained ?p)) (inside ?p cabinet_0)))
changes: >-
  The soap is inside a random sink cell (the paper's copy always used the sink's top-left cell). The goal names
  the only cabinet (the paper's copy accepted any cabinet).
variants:
  gen:
    description: adds a plate on the second countertop, a dish never seen in training that needs no washing.
    objects: {plate: 1}
    init_add:
      - (ontop plate_0 countertop_1)

key: cleaning_a_car
version: 0
description: >-
  Clean the dusty car by bringing the rag to it (e.g. dropping it on the car roof), then put the rag and the soap,
  which start on top of the shelf, into the bucket. No water is needed; the sink is a distractor.
bddl: cleaning_a_car/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 110
objects: {car: 1, rag: 1, shelf: 1, soap: 1, bucket: 1, sink: 1}
init:
  - (ontop rag_0 shelf_0)
  - (ontop soap_0 shelf_0)
  - (dusty car_0)
goal: (and (not (dusty car_0)) (inside rag_0 bucket_0) (inside soap_0 bucket_0))
changes: >-
  max_steps raised from 90 (the paper's MAX_STEPS) to 110: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 98 steps (mean 48.8), and the horizon is the next multiple of 10 above 1.1 x
  that worst case, so that every sampled layout can be solved in time (the paper's scripted expert kept only
  the layouts it solved).
variants:
  gen:
    description: >-
      adds a towel on the floor, a second cleaning tool never seen in training (it can also clean the car).
    objects: {towel: 1}
    init_add:
      - (onfloor towel_0)

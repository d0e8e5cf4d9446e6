key: moving_boxes_to_storage
version: 0
description: >-
  Two rooms joined by one open door; one carton is in each room. Carry one carton through the doorway and stack it
  on the other (drop it at level 1 on the other carton's cell). The shelf in the second room plays no role.
bddl: moving_boxes_to_storage/problem0
room: {size: 16, rows: 1, cols: 2}
max_steps: 90
objects: {carton: 2, shelf: 1}
init:
  - (inroom carton_0 0)
  - (inroom carton_1 1)
  - (inroom shelf_0 1)
goal: (or (ontop carton_0 carton_1) (ontop carton_1 carton_0))
changes: >-
  max_steps raised from 60 (the paper's MAX_STEPS) to 90: over 6000 seeds per variant the shortest-path knowledge
  expert needs up to 74 steps (mean 38.0), and the horizon is the next multiple of 10 above 1.1 x that worst case,
  so that every sampled layout can be solved in time (the paper's scripted expert kept only the layouts it
  solved). Doorways stay free: the sampler never places an object on a doorway cell or on a cell next to one (the
  original puts an object right at the doorway in about 1 in 12 watering_houseplants and 1 in 75
  moving_boxes_to_storage layouts), so the one door between the rooms is never blocked at reset; see
  docs/architecture.md, section 2.2.
variants:
  gen:
    description: adds a basket (an unpickable obstacle never seen in training) in the first room.
    objects: {basket: 1}
    init_add:
      - (inroom basket_0 0)

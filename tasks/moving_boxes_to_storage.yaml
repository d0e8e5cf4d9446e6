key: moving_boxes_to_storage
version: 0
description: >-
  Two rooms joined by one open door; one carton is in each room. Carry one carton through the doorway and stack it
  on the other (drop it at level 1 on the other carton's cell). The shelf in the second room plays no role.
bddl: moving_boxes_to_storage/problem0
room: {size: 16, rows: 1, cols: 2}
max_steps: 60
objects: {carton: 2, shelf: 1}
init:
  - (inroom carton_0 0)
  - (inroom carton_1 1)
  - (inroom shelf_0 1)
goal: (or (ontop carton_0 carton_1) (ontop carton_1 carton_0))
variants:
  gen:
    description: adds a basket (an unpickable obstacle never seen in training) in the first room.
    objects: {basket: 1}
    init_add:
      - (inroom basket_0 0)

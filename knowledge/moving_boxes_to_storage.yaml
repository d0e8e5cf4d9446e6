task: moving_boxes_to_storage
description: Pick the nearest carton, carry it (through the doorway if needed) and stack it on the other one.
provenance: >-
  ABIL MovingBoxesToStorage rule cascade (trainval-inst-abil-bc.py); its two goto legs (to the door, then to the
  carton) are one place_on operator here, planned by shortest path.
predicates:
  - (handsfree)
  - (inhand ?c - carton)
  - (ontop ?a - carton ?b - carton)
nodes:
  done: (exists (?a - carton) (exists (?b - carton) (ontop ?a ?b)))
  carrying: (exists (?c - carton) (inhand ?c))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: carrying
    operator: pick
    args: (?c - carton)
  - from: carrying
    to: done
    operator: place_on
    args: (?a ?b - carton)

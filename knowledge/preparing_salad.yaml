task: preparing_salad
description: >-
  Take the knife from the cabinet (opened when needed), slice the apples and, with the refrigerator open, the
  tomatoes; put the knife back into an open container. Set each plate out on a free floor cell next to the countertop;
  put one sliced apple and one sliced tomato on top of each plate (nearest first throughout).
provenance: >-
  ABIL-style pick/place and slicing nodes (making_tea's knife handling, trainval-put-abil-bc.py); the paper has no
  PreparingSalad task. The plates are set out next to the countertop, where the apples are (the sink, in a corner,
  walled in the refrigerator's cells in one layout of 500).
predicates:
  - (handsfree)
  - (open ?c - cabinet electric_refrigerator)
  - (inhand ?x - carving_knife plate apple tomato)
  - (sliced ?x - apple tomato)
  - (inside ?k - carving_knife ?c - cabinet electric_refrigerator)
  - (onfloor ?p - plate)
  - (ontop ?x - apple tomato ?p - plate)
nodes:
  done: >-
    (and (forall (?a - apple) (and (sliced ?a) (exists (?p - plate) (ontop ?a ?p))))
         (forall (?p - plate) (exists (?a - apple) (ontop ?a ?p)))
         (forall (?t - tomato) (and (sliced ?t) (exists (?p - plate) (ontop ?t ?p))))
         (forall (?p - plate) (exists (?t - tomato) (ontop ?t ?p))))
  cut: >-
    (and (exists (?k - carving_knife) (inhand ?k)) (exists (?x - apple tomato) (not (sliced ?x))))
  stow_knife: (exists (?k - carving_knife) (inhand ?k))
  carry_plate: (exists (?p - plate) (inhand ?p))
  carry_food: (exists (?x - apple tomato) (inhand ?x))
  get_knife: (exists (?x - apple tomato) (not (sliced ?x)))
  free: (handsfree)
initial: get_knife
accepting: [done]
edges:
  - from: get_knife
    to: cut
    operator: pick
    args: (?k - carving_knife)
    if: (exists (?c - cabinet) (open ?c))
  - from: get_knife
    to: get_knife
    operator: open
    args: (?c - cabinet)
    description: the knife lies in the cabinet, opened when it cannot be reached
  - from: cut
    to: [cut, stow_knife]
    operator: slice
    args: (?x - apple tomato ?k - carving_knife)
  - from: cut
    to: cut
    operator: open
    args: (?f - electric_refrigerator)
    description: the tomatoes lie in the refrigerator, opened when they cannot be reached
  - from: stow_knife
    to: free
    operator: place_in
    args: (?k - carving_knife ?c - cabinet electric_refrigerator)
    if: (open ?c)
  - from: stow_knife
    to: stow_knife
    operator: open
    args: (?c - cabinet electric_refrigerator)
  - from: free
    to: carry_plate
    operator: pick
    args: (?p - plate)
    if: (not (onfloor ?p))
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
    description: the plates lie in the cabinet (closed again only if the agent chose to)
  - from: carry_plate
    to: free
    operator: place_next_to
    args: (?p - plate ?t - countertop)
  - from: free
    to: carry_food
    operator: pick
    args: (?x - apple tomato)
    if: >-
      (and (forall (?p - plate) (onfloor ?p)) (not (exists (?p - plate) (ontop ?x ?p))))
  - from: carry_food
    to: [free, done]
    operator: place_on
    args: (?a - apple ?p - plate)
    if: (not (exists (?b - apple) (ontop ?b ?p)))
  - from: carry_food
    to: [free, done]
    operator: place_on
    args: (?t - tomato ?p - plate)
    if: (not (exists (?u - tomato) (ontop ?u ?p)))

task: preparing_salad
description: >-
  Take the knife from the cabinet (opened when needed), slice the apples and, with the refrigerator open, the
  tomatoes; put the knife back into an open container. Set a plate out on a free floor cell next to the countertop and
  put one sliced apple and one sliced tomato on top of it; then the next plate (nearest first throughout).
provenance: >-
  ABIL-style pick/place and slicing nodes (making_tea's knife handling, trainval-put-abil-bc.py); the paper has no
  PreparingSalad task. The plates are set out next to the countertop, where the apples are (the sink, in a corner,
  walled in the refrigerator's cells in one layout of 500). A plate is filled before the next is set out: with
  both plates set out first, the second found no free cell next to the countertop in 2 layouts of 1,000 (seeds
  724 and 807), every cell left being the only one from which an apple or a tomato could still be reached (next
  to the cabinet instead failed the same way on gen seed 415).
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
    if: >-
      (and (not (onfloor ?p))
           (forall (?q - plate)
             (or (not (onfloor ?q))
                 (and (exists (?a - apple) (ontop ?a ?q)) (exists (?t - tomato) (ontop ?t ?q))))))
    description: the next plate only once every plate set out holds its apple and tomato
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
    args: (?a - apple)
    if: >-
      (and (not (exists (?p - plate) (ontop ?a ?p)))
           (exists (?p - plate) (and (onfloor ?p) (not (exists (?b - apple) (ontop ?b ?p))))))
  - from: free
    to: carry_food
    operator: pick
    args: (?t - tomato)
    if: >-
      (and (not (exists (?p - plate) (ontop ?t ?p)))
           (exists (?p - plate) (and (onfloor ?p) (not (exists (?u - tomato) (ontop ?u ?p))))))
  - from: carry_food
    to: [free, done]
    operator: place_on
    args: (?a - apple ?p - plate)
    if: (and (onfloor ?p) (not (exists (?b - apple) (ontop ?b ?p))))
  - from: carry_food
    to: [free, done]
    operator: place_on
    args: (?t - tomato ?p - plate)
    if: (and (onfloor ?p) (not (exists (?u - tomato) (ontop ?u ?p))))

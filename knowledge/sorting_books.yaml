task: sorting_books
description: >-
  Pick-and-place loop: pick a book or hardback that is not on the shelf yet (nearest first), put it on top of
  the shelf; repeat until all four are there.
provenance: ABIL SortingBooks pick/place nodes (trainval-put-abil-bc.py), segmented by handsfree.
predicates:
  - (handsfree)
  - (inhand ?b - book hardback)
  - (ontop ?b - book hardback ?s - shelf)
nodes:
  done: (forall (?b - book hardback) (exists (?s - shelf) (ontop ?b ?s)))
  holding: (exists (?b - book hardback) (inhand ?b))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: holding
    operator: pick
    args: (?b - book hardback)
    if: (not (exists (?s - shelf) (ontop ?b ?s)))
  - from: holding
    to: [free, done]
    operator: place_on
    args: (?b - book hardback ?s - shelf)

task: boxing_books_up_for_storage
description: >-
  Pick-and-place loop: pick a book that is not in the box yet (nearest first; from the floor or from the shelf
  top), drop it into a free box cell.
provenance: >-
  ABIL BoxingBooksUpForStorage pick/place nodes (trainval-put-abil-bc.py); the paper's code has no knowledge loss
  and no data worker for this task.
predicates:
  - (handsfree)
  - (inhand ?b - book)
  - (inside ?b - book ?x - box)
nodes:
  done: (forall (?b - book) (exists (?x - box) (inside ?b ?x)))
  holding: (exists (?b - book) (inhand ?b))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: holding
    operator: pick
    args: (?b - book)
    if: (not (exists (?x - box) (inside ?b ?x)))
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?b - book ?x - box)

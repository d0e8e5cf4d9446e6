task: laying_wood_floors
description: >-
  Pick a board that has no neighbouring board (nearest first) and drop it on a free floor cell next to another
  board, preferably one that has no neighbour either (pairs two lonely boards at once); repeat until every board
  touches another. The layout can satisfy the goal at reset (the initial state is then accepting).
provenance: >-
  ABIL LayingWoodFloors pick/place nodes (trainval-put-abil-bc.py); the paper's expert built a fixed 2x2 block at
  (7..8, 7..8) after moving the hammer or saw away, here boards are paired wherever they are.
predicates:
  - (handsfree)
  - (inhand ?p - plywood)
  - (onfloor ?p - plywood)
  - (nextto ?p ?q - plywood)
nodes:
  done: (forall (?p - plywood) (and (onfloor ?p) (exists (?q - plywood) (nextto ?p ?q))))
  carrying: (exists (?p - plywood) (inhand ?p))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: carrying
    operator: pick
    args: (?p - plywood)
    if: (not (exists (?q - plywood) (nextto ?p ?q)))
  - from: carrying
    to: [free, done]
    operator: place_next_to
    args: (?p ?q - plywood)
    if: (and (onfloor ?q) (not (exists (?r - plywood) (nextto ?q ?r))))
    description: first choice, next to a board that has no neighbour either
  - from: carrying
    to: [free, done]
    operator: place_next_to
    args: (?p ?q - plywood)
    if: (onfloor ?q)

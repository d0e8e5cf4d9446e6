task: putting_away_dishes_after_cleaning
description: >-
  Pick-and-place loop over the plates (nearest first) into the cabinet, with an optional edge: open the cabinet
  only if it is still closed (the expert does it when it arrives there with the first plate).
provenance: ABIL PuttingAwayDishesAfterCleaning pick/place nodes with the optional open (trainval-put-abil-bc.py).
predicates:
  - (handsfree)
  - (open ?c - cabinet)
  - (inhand ?p - plate)
  - (inside ?p - plate ?c - cabinet)
nodes:
  done: (forall (?p - plate) (exists (?c - cabinet) (inside ?p ?c)))
  holding: (exists (?p - plate) (inhand ?p))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: holding
    to: holding
    operator: open
    args: (?c - cabinet)
    description: optional, only while the cabinet is closed (the operator's precondition)
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?p - plate ?c - cabinet)
    if: (open ?c)
  - from: free
    to: holding
    operator: pick
    args: (?p - plate)
    if: (not (exists (?c - cabinet) (inside ?p ?c)))
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
    description: order-free alternative, opening the cabinet before picking any plate

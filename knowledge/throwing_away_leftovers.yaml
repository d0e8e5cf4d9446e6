task: throwing_away_leftovers
description: >-
  Pick-and-place loop: pick a hamburger that is not in the ashcan yet (nearest first) from its plate, drop it
  into the ashcan; one loop serves 1, 2 or 3 hamburgers.
provenance: ABIL Throwing_away_leftovers pick/place nodes (trainval-put-abil-bc.py), segmented by handsfree.
predicates:
  - (handsfree)
  - (inhand ?h - hamburger)
  - (inside ?h - hamburger ?a - ashcan)
nodes:
  done: (forall (?h - hamburger) (exists (?a - ashcan) (inside ?h ?a)))
  holding: (exists (?h - hamburger) (inhand ?h))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: holding
    operator: pick
    args: (?h - hamburger)
    if: (not (exists (?a - ashcan) (inside ?h ?a)))
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?h - hamburger ?a - ashcan)

task: washing_pots_and_pans
description: >-
  Clean, then put away. Take the soaked scrub brush and drop it on each stained pot in turn (nearest first; the
  soaked brush removes the stain in the drop's step), picking it up again while pots are still stained; then
  put the teapot, kettle and pan into the cabinet (opened when first needed). The sink is not needed.
provenance: ABIL Washing_pots_and_pans clean/put nodes (trainval-clean-abil-bc.py), without the optional sink visit.
predicates:
  - (handsfree)
  - (open ?c - cabinet)
  - (inhand ?x - teapot kettle pan scrub_brush)
  - (stained ?p - teapot kettle pan)
  - (inside ?p - teapot kettle pan ?c - cabinet)
nodes:
  done: >-
    (forall (?p - teapot kettle pan) (and (not (stained ?p)) (exists (?c - cabinet) (inside ?p ?c))))
  scrubbing: (exists (?b - scrub_brush) (inhand ?b))
  cleaning: (exists (?p - teapot kettle pan) (stained ?p))
  putting: (exists (?p - teapot kettle pan) (inhand ?p))
  free: (handsfree)
initial: cleaning
accepting: [done]
edges:
  - from: cleaning
    to: scrubbing
    operator: pick
    args: (?b - scrub_brush)
  - from: scrubbing
    to: [cleaning, free]
    operator: place_on
    args: (?b - scrub_brush ?p - teapot kettle pan)
    if: (stained ?p)
    del: (stained ?p)
    description: the soaked brush removes the stain of the pot it lands on (conditional effect)
  - from: putting
    to: putting
    operator: open
    args: (?c - cabinet)
    description: optional, only while the cabinet is closed (the operator's precondition)
  - from: putting
    to: [free, done]
    operator: place_in
    args: (?p - teapot kettle pan ?c - cabinet)
    if: (open ?c)
  - from: free
    to: putting
    operator: pick
    args: (?p - teapot kettle pan)
    if: (not (exists (?c - cabinet) (inside ?p ?c)))
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
    description: order-free alternative, opening the cabinet before picking a pot

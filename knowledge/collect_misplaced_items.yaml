task: collect_misplaced_items
description: >-
  Pick-and-place loop: pick a misplaced item that is not on the table yet (nearest first), put it on top of the
  table. The gym shoe lies inside the closed cabinet: when it is the only item left to pick, the cabinet is
  opened first (the optional edge; the expert falls back to it when no pick can be realised).
provenance: ABIL CollectMisplacedItems pick/place nodes (trainval-put-abil-bc.py), plus the open of our closed cabinet.
predicates:
  - (handsfree)
  - (open ?c - cabinet)
  - (inhand ?o - gym_shoe necklace notebook sock)
  - (ontop ?o - gym_shoe necklace notebook sock ?t - table)
nodes:
  done: (forall (?o - gym_shoe necklace notebook sock) (exists (?t - table) (ontop ?o ?t)))
  holding: (exists (?o - gym_shoe necklace notebook sock) (inhand ?o))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: holding
    operator: pick
    args: (?o - gym_shoe necklace notebook sock)
    if: (not (exists (?t - table) (ontop ?o ?t)))
  - from: holding
    to: [free, done]
    operator: place_on
    args: (?o - gym_shoe necklace notebook sock ?t - table)
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
  - from: holding
    to: holding
    operator: open
    args: (?c - cabinet)
    description: order-free alternative, opening the cabinet while carrying an item

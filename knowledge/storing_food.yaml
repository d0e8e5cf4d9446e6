task: storing_food
description: >-
  Pick-and-place loop: pick a food item that is not in the cabinet yet (nearest first) from the countertop and
  drop it into the cabinet, opened when first needed.
provenance: >-
  The pick/place nodes of the ABIL put-away tasks (trainval-put-abil-bc.py) with the optional open of
  organizing_file_cabinet; the paper has no StoringFood task.
predicates:
  - (handsfree)
  - (open ?c - cabinet)
  - (inhand ?f - oatmeal chip vegetable_oil sugar)
  - (inside ?f - oatmeal chip vegetable_oil sugar ?c - cabinet)
nodes:
  done: (forall (?f - oatmeal chip vegetable_oil sugar) (exists (?c - cabinet) (inside ?f ?c)))
  holding: (exists (?f - oatmeal chip vegetable_oil sugar) (inhand ?f))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: holding
    to: holding
    operator: open
    args: (?c - cabinet)
    description: optional, only while the cabinet is closed
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?f - oatmeal chip vegetable_oil sugar ?c - cabinet)
    if: (open ?c)
  - from: free
    to: holding
    operator: pick
    args: (?f - oatmeal chip vegetable_oil sugar)
    if: (not (exists (?c - cabinet) (inside ?f ?c)))
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
    description: order-free alternative, opening the cabinet before picking anything

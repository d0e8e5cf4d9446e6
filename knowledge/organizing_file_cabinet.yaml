task: organizing_file_cabinet
description: >-
  Pick-and-place loop: pick a document or folder not yet in the cabinet, or the marker not yet on the table
  (nearest first); documents and folders go into the cabinet (opened when first needed), the marker on top of
  the table.
provenance: ABIL OrganizingFileCabinet pick/place nodes with the optional open (trainval-put-abil-bc.py).
predicates:
  - (handsfree)
  - (open ?c - cabinet)
  - (inhand ?x - document folder marker)
  - (inside ?x - document folder ?c - cabinet)
  - (ontop ?m - marker ?t - table)
nodes:
  done: >-
    (and (forall (?x - document folder) (exists (?c - cabinet) (inside ?x ?c)))
         (forall (?m - marker) (exists (?t - table) (ontop ?m ?t))))
  holding: (exists (?x - document folder marker) (inhand ?x))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: holding
    to: holding
    operator: open
    args: (?c - cabinet)
    if: (exists (?x - document folder) (inhand ?x))
    description: optional, only while the cabinet is closed and a paper is carried
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?x - document folder ?c - cabinet)
    if: (open ?c)
  - from: holding
    to: [free, done]
    operator: place_on
    args: (?m - marker ?t - table)
  - from: free
    to: holding
    operator: pick
    args: (?x - document folder)
    if: (not (exists (?c - cabinet) (inside ?x ?c)))
  - from: free
    to: holding
    operator: pick
    args: (?m - marker)
    if: (not (exists (?t - table) (ontop ?m ?t)))
  - from: free
    to: free
    operator: open
    args: (?c - cabinet)
    description: order-free alternative, opening the cabinet before picking anything

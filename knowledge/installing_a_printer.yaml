task: installing_a_printer
description: >-
  Pick the printer up, put it on top of the table, switch it on. Order-free: the printer may also be switched on
  before it is picked up (the expert picks first: KB edge order is its priority).
provenance: >-
  ABIL install-a-printer rule cascade (trainval-inst-abil-bc.py) and its knowledge loss (mini_nn_abl.py): the same
  chain pick -> place_on -> toggle; the goto sub-policies are the navigation part of each operator here.
predicates:
  - (handsfree)
  - (inhand ?p - printer)
  - (ontop ?p - printer ?t - table)
  - (toggled_on ?p - printer)
nodes:
  done: (forall (?p - printer) (and (toggled_on ?p) (exists (?t - table) (ontop ?p ?t))))
  placed: (forall (?p - printer) (exists (?t - table) (ontop ?p ?t)))
  carrying: (exists (?p - printer) (inhand ?p))
  find: (handsfree)
initial: find
accepting: [done]
edges:
  - from: find
    to: carrying
    operator: pick
    args: (?p - printer)
    if: (not (exists (?t - table) (ontop ?p ?t)))
  - from: carrying
    to: [placed, done]
    operator: place_on
    args: (?p - printer ?t - table)
  - from: placed
    to: done
    operator: toggle_on
    args: (?p - printer)
  - from: find
    to: find
    operator: toggle_on
    args: (?p - printer)
    description: order-free branch, switching the printer on while it is still on the floor

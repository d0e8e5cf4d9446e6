task: put
description: >-
  Pick the ball up and drop it next to the box (paper: NAV(ball) -> PICKUP -> NAV(box) -> PLACE); either object
  may be moved, so the box-first branch is here too (the bot always moves the ball).
provenance: >-
  ABIL BabyAI put rule cascade (babyai-abil-bc.py make_action) and its knowledge loss (babyai_nn_abl.py).
predicates:
  - (handsfree)
  - (inhand ?o - ball box)
  - (nextto ?a - ball ?b - box)
init:
  - (not (exists (?a - ball) (exists (?b - box) (nextto ?a ?b))))
nodes:
  done: (exists (?a - ball) (exists (?b - box) (nextto ?a ?b)))
  carrying: (exists (?o - ball box) (inhand ?o))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: free
    to: carrying
    operator: pick
    args: (?o - ball)
  - from: carrying
    to: done
    operator: place_next_to
    args: (?o - ball ?q - box)
  - from: free
    to: carrying
    operator: pick
    args: (?o - box)
    description: the other way round (the paper's expert moves the box in half its demonstrations)
  - from: carrying
    to: done
    operator: place_next_to
    args: (?o - box ?q - ball)

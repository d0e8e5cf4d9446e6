task: open
description: >-
  Navigate to a door of the mission's colour and toggle it open (paper: NAV(door of colour c) -> TOGGLE).
provenance: >-
  ABIL BabyAI open rule cascade (babyai-abil-bc.py make_action) and its knowledge loss (babyai_nn_abl.py).
predicates:
  - (open ?d - door)
  - (matches ?d - door ?m - mission)
init:
  - (forall (?m - mission) (exists (?d - door) (matches ?d ?m)))
nodes:
  done: (exists (?d - door) (exists (?m - mission) (and (open ?d) (matches ?d ?m))))
  closed: (forall (?d - door) (not (open ?d)))
initial: closed
accepting: [done]
edges:
  - from: closed
    to: done
    operator: toggle
    args: (?d - door ?m - mission)
    if: (matches ?d ?m)

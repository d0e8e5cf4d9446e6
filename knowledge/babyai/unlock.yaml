task: unlock
description: >-
  Navigate to the key of the mission door's colour, pick it up, navigate to that door and toggle it (the key
  unlocks it): the paper's NAV(key c) -> PICKUP -> NAV(door c) -> TOGGLE.
provenance: >-
  ABIL BabyAI unlock rule cascade (babyai-abil-bc.py make_action) and its knowledge loss (babyai_nn_abl.py).
predicates:
  - (handsfree)
  - (inhand ?k - key)
  - (open ?d - door)
  - (matches ?d - door ?m - mission)
  - (fits ?k - key ?m - mission)
init:
  - (forall (?m - mission) (forn (1) (?d - door) (matches ?d ?m)))
  - (forall (?m - mission) (forn (1) (?k - key) (fits ?k ?m)))
nodes:
  done: (exists (?d - door) (exists (?m - mission) (and (open ?d) (matches ?d ?m))))
  carrying: (exists (?k - key) (inhand ?k))
  find: (handsfree)
initial: find
accepting: [done]
edges:
  - from: find
    to: carrying
    operator: pick
    args: (?k - key ?m - mission)
    if: (fits ?k ?m)
  - from: carrying
    to: done
    operator: toggle
    args: (?d - door ?m - mission)
    if: (matches ?d ?m)

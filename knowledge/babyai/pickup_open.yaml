task: pickup_open
description: >-
  The compositional split. Pickup half: navigate to the described object and pick it up. Open half: with the
  door's key in hand, navigate to the door of the mission's colour and toggle it. Unlock (evaluation): chain
  them, picking the key that fits the described door first. One FSM for all three: its
  working node covers both starts (hands free, key in hand).
provenance: >-
  ABIL BabyAI pickup, open and unlock rule cascades (babyai-abil-bc.py make_action); the paper evaluates its
  generalization-trained policy with the unlock state machine.
predicates:
  - (handsfree)
  - (inhand ?o - thing any key)
  - (open ?d - door any)
  - (matches ?o - thing any key door ?m - mission)
  - (fits ?k - thing key ?m - mission)
init:
  - (forall (?m - mission) (forn (1) (?o - thing any key door) (matches ?o ?m)))
  - (forall (?m - mission) (forall (?k - key) (not (matches ?k ?m))))
  - (forall (?m - mission) (imply (exists (?d - door) (matches ?d ?m)) (forn (1) (?k - thing key) (fits ?k ?m))))
nodes:
  done: >-
    (exists (?m - mission) (or (exists (?o - thing any key) (and (inhand ?o) (matches ?o ?m)))
                               (exists (?d - door any) (and (open ?d) (matches ?d ?m)))))
  work: (or (handsfree) (exists (?o - thing any key) (inhand ?o)))
initial: work
accepting: [done]
edges:
  - from: work
    to: done
    operator: pick
    args: (?o - thing any ?m - mission)
    if: (matches ?o ?m)
  - from: work
    to: work
    operator: pick
    args: (?k - key ?m - mission)
    if: (fits ?k ?m)
  - from: work
    to: done
    operator: toggle
    args: (?d - door any ?m - mission)
    if: (and (matches ?d ?m) (not (handsfree)))
    description: with the key in hand (held from the start in the open half, picked in unlock)

task: pickup
description: >-
  Navigate to an object the mission describes and pick it up (paper: NAV(target) -> PICKUP). The bot sometimes
  moves another object out of its way first (pick, drop).
provenance: >-
  ABIL BabyAI pickup rule cascade (babyai-abil-bc.py make_action); the obstacle edges cover BabyAIBot.
predicates:
  - (handsfree)
  - (inhand ?o - thing)
  - (matches ?o - thing ?m - mission)
init:
  - (forall (?m - mission) (exists (?o - thing) (matches ?o ?m)))
nodes:
  done: (exists (?o - thing) (exists (?m - mission) (and (inhand ?o) (matches ?o ?m))))
  clearing: (exists (?o - thing) (inhand ?o))
  find: (handsfree)
initial: find
accepting: [done]
edges:
  - from: find
    to: done
    operator: pick
    args: (?o - thing ?m - mission)
    if: (matches ?o ?m)
  - from: find
    to: clearing
    operator: pick
    args: (?o - thing ?m - mission)
    if: (not (matches ?o ?m))
    description: an obstacle on the way
  - from: clearing
    to: find
    operator: drop
    args: (?o - thing)

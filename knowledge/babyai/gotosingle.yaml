task: gotosingle
description: >-
  Navigate until facing an object the mission describes (paper: one NAV node; the environment ends the episode
  when the agent faces the target). The bot sometimes moves an object out of its way (pick, drop) first.
provenance: >-
  ABIL BabyAI goto/gotosingle rule (babyai-abil-bc.py make_action: always nav(mission tokens, filter type and
  colour)); the obstacle edges cover BabyAIBot, which may clear its path.
predicates:
  - (handsfree)
  - (inhand ?o - thing)
  - (matches ?o - thing ?m - mission)
  - (reached ?o - thing ?m - mission)
init:
  - (forall (?m - mission) (exists (?o - thing) (matches ?o ?m)))
nodes:
  done: (exists (?o - thing) (exists (?m - mission) (reached ?o ?m)))
  clearing: (exists (?o - thing) (inhand ?o))
  find: (handsfree)
initial: find
accepting: [done]
edges:
  - from: find
    to: done
    operator: goto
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

task: watering_houseplants
description: >-
  Pick a plant that is not watered yet (nearest first), carry it to the sink, switch the sink on the first time
  (optional edge), drop the plant into the running sink, which soaks it in the same step.
provenance: ABIL WateringHouseplants pick/place nodes with the first-time toggle (trainval-put-abil-bc.py).
predicates:
  - (handsfree)
  - (toggled_on ?s - sink)
  - (inhand ?p - pot_plant)
  - (soaked ?p - pot_plant)
nodes:
  done: (forall (?p - pot_plant) (soaked ?p))
  holding: (exists (?p - pot_plant) (inhand ?p))
  free: (handsfree)
initial: free
accepting: [done]
edges:
  - from: holding
    to: holding
    operator: toggle_on
    args: (?s - sink)
    description: optional, only while the sink is off (the operator's precondition)
  - from: holding
    to: [free, done]
    operator: place_in
    args: (?p - pot_plant ?s - sink)
    if: (toggled_on ?s)
    add: (soaked ?p)
    description: the running sink soaks what is dropped into it (conditional effect)
  - from: free
    to: holding
    operator: pick
    args: (?p - pot_plant)
    if: (not (soaked ?p))
  - from: free
    to: free
    operator: toggle_on
    args: (?s - sink)
    description: order-free alternative, switching the sink on before carrying any plant

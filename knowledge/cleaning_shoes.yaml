task: cleaning_shoes
description: >-
  Switch the sink on, soak the rag in it (dropping it into the running sink soaks it in the same step), then
  drop the soaked rag on each dirty shoe in turn (nearest first): a soaked scrubber removes the stain and a
  cleaning tool the dust, in the drop's step. The towel stays on the floor.
provenance: >-
  ABIL CleaningShoes pick/place nodes and the sink toggle (trainval-put-abil-bc.py). The paper's expert dropped
  the towel into the sink, which no longer satisfies onfloor (see tasks/cleaning_shoes.yaml); the rag alone does.
predicates:
  - (handsfree)
  - (toggled_on ?s - sink)
  - (inhand ?r - rag)
  - (soaked ?r - rag)
  - (stained ?x - shoe)
  - (dusty ?x - shoe)
  - (onfloor ?t - towel)
nodes:
  done: >-
    (and (forall (?x - shoe) (and (not (stained ?x)) (not (dusty ?x))))
         (forall (?t - towel) (onfloor ?t)))
  sink_off: (forall (?s - sink) (not (toggled_on ?s)))
  carrying_dry: (exists (?r - rag) (and (inhand ?r) (not (soaked ?r))))
  carrying_wet: (exists (?r - rag) (and (inhand ?r) (soaked ?r)))
  free: (handsfree)
initial: sink_off
accepting: [done]
edges:
  - from: sink_off
    to: free
    operator: toggle_on
    args: (?s - sink)
  - from: free
    to: [carrying_dry, carrying_wet]
    operator: pick
    args: (?r - rag)
  - from: carrying_dry
    to: free
    operator: place_in
    args: (?r - rag ?s - sink)
    if: (toggled_on ?s)
    add: (soaked ?r)
    description: the running sink soaks the rag dropped into it (conditional effect)
  - from: carrying_wet
    to: [free, done]
    operator: place_on
    args: (?r - rag ?x - shoe)
    if: (or (stained ?x) (dusty ?x))
    del: (stained ?x) (dusty ?x)
    description: a soaked rag removes the stain and the dust of the shoe it lands on (conditional effect)

task: cleaning_a_car
description: >-
  Clean, then put away. Take the rag from the shelf and drop it on the car (a cleaning tool at the car's cell
  removes the dust in the same step); then put the rag and the soap into the bucket (nearest first).
provenance: ABIL CleaningACar clean/put nodes (trainval-clean-abil-bc.py) and its change-point knowledge loss.
predicates:
  - (handsfree)
  - (dusty ?c - car)
  - (inhand ?x - rag soap)
  - (inside ?x - rag soap ?b - bucket)
nodes:
  done: >-
    (and (forall (?c - car) (not (dusty ?c)))
         (forall (?x - rag soap) (exists (?b - bucket) (inside ?x ?b))))
  clean_carrying: (and (exists (?c - car) (dusty ?c)) (exists (?r - rag) (inhand ?r)))
  clean: (exists (?c - car) (dusty ?c))
  put_carrying: (exists (?x - rag soap) (inhand ?x))
  put: (handsfree)
initial: clean
accepting: [done]
edges:
  - from: clean
    to: clean_carrying
    operator: pick
    args: (?r - rag)
  - from: clean_carrying
    to: put
    operator: place_on
    args: (?r - rag ?c - car)
    if: (dusty ?c)
    del: (dusty ?c)
    description: the rag (a cleaner) at the car's cell removes the dust (conditional effect)
  - from: put
    to: put_carrying
    operator: pick
    args: (?x - rag soap)
    if: (not (exists (?b - bucket) (inside ?x ?b)))
  - from: put_carrying
    to: [put, done]
    operator: place_in
    args: (?x - rag soap ?b - bucket)

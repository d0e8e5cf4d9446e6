task: opening_packages
description: Open every package, nearest first; one loop serves 1, 2 or 3 packages.
provenance: ABIL opening_packages rule cascade (trainval-inst-abil-bc.py), seek/at nodes merged into one operator.
predicates:
  - (open ?p - package)
nodes:
  done: (forall (?p - package) (open ?p))
  opening: (exists (?p - package) (not (open ?p)))
initial: opening
accepting: [done]
edges:
  - from: opening
    to: [opening, done]
    operator: open
    args: (?p - package)

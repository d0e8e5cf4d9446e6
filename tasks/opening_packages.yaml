key: opening_packages
version: 0
description: >-
  Open every package: walk to each closed package on the floor and use the open action while facing it. The
  count variants (1, 2, 3 packages) form the compositional split.
bddl: opening_packages/problem0
room: {size: 16, rows: 1, cols: 1}
max_steps: 60
objects: {package: 2}
init:
  - (forall (?p - package) (onfloor ?p))
goal: (forall (?p - package) (open ?p))
variants:
  n1:
    description: one package (the paper's Open 1, the compositional training task).
    objects: {package: 1}
    max_steps: 30
  n3:
    description: three packages (the paper's Open 3, a compositional evaluation task).
    objects: {package: 3}
    max_steps: 80
  gen:
    description: adds a basket on the floor, an unpickable obstacle never seen in training.
    objects: {basket: 1}
    init_add:
      - (onfloor basket_0)

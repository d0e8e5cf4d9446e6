key: collect_misplaced_items
version: 2
description: >-
  Gather five misplaced items onto the table: a necklace and a sock from the floor, a sock from the sofa, a gym shoe
  from inside the closed cabinet and a notebook from under the table itself. The notebook must be lifted from level
  0 to the table top, and the cabinet must be opened first.
bddl: collect_misplaced_items/problem0
room: {size: 12, rows: 1, cols: 1}
max_steps: 180
objects: {gym_shoe: 1, necklace: 1, notebook: 1, sock: 2, cabinet: 1, sofa: 1, table: 1}
init:
  - (onfloor necklace_0)
  - (inside gym_shoe_0 cabinet_0)
  - (under notebook_0 table_0)
  - (ontop sock_0 sofa_0)
  - (onfloor sock_1)
goal: (forall (?o - gym_shoe necklace notebook sock) (ontop ?o table_0))
changes: >-
  The paper's copy writes the gym shoe into a cabinet cell at dim 2 without flagging it inside, so it is visible
  and reachable while the cabinet is closed. In our engine an item in a container's cell is inside it: the gym
  shoe lies inside the closed cabinet (at the lowest free level of a cabinet cell) and the agent must open the
  cabinet to reach it (one more sub-task than in the paper). The same holds for the Gen rag.
  max_steps raised from 120 (the paper's MAX_STEPS) to 180: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 159 steps (gen; 143 in base; mean 80.2 in base, 80.5 in gen), and the horizon is
  the next multiple of 10 above 1.1 x that worst case, so that every sampled layout can be solved in time (the
  paper's scripted expert kept only the layouts it solved; here the gym shoe must also be taken out of the
  closed cabinet).
  Version 1: items placed inside the same container at reset use distinct cells, as in the paper's copy
  (version 0 could stack two in one cell: the gen variant's rag and the gym shoe).
  Version 2: max_steps 170 -> 180. The expert no longer chooses where to open the cabinet from the cell of the
  gym shoe inside it, which the agent cannot see (its worst case went from 152 to 159 steps; the rule above).
variants:
  gen:
    description: >-
      adds a rag inside the cabinet, a cleaning tool never seen in training that does not belong on the table.
    objects: {rag: 1}
    init_add:
      - (inside rag_0 cabinet_0)

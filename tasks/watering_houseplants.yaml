key: watering_houseplants
version: 0
description: >-
  Two rooms joined by one open door; two potted plants stand in the first room, one plant and the sink in the
  second. Water every plant: bring it to the switched-on sink (e.g. drop it into the sink), which soaks it.
bddl: watering_houseplants/problem0
room: {size: 10, rows: 1, cols: 2}
max_steps: 150
objects: {pot_plant: 3, sink: 1}
init:
  - (inroom pot_plant_0 0)
  - (inroom pot_plant_1 0)
  - (inroom pot_plant_2 1)
  - (inroom sink_0 1)
goal: (forall (?p - pot_plant) (soaked ?p))
changes: >-
  max_steps raised from 100 (the paper's MAX_STEPS) to 150: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 134 steps (mean 75.8), and the horizon is the next multiple of 10 above 1.1 x that
  worst case, so that every sampled layout can be solved in time (the paper's scripted expert kept only the
  layouts it solved). Doorways stay free: the sampler never places an object on a doorway cell or on a cell next
  to one (the original puts an object right at the doorway in about 1 in 12 watering_houseplants and 1 in 75
  moving_boxes_to_storage layouts), so the one door between the rooms is never blocked at reset; see
  docs/architecture.md, section 2.2.
variants:
  gen:
    description: adds a teapot in the first room, a kitchen object never seen in training that needs no water.
    objects: {teapot: 1}
    init_add:
      - (inroom teapot_0 0)

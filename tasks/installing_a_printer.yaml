key: installing_a_printer
version: 0
description: >-
  Pick the printer up from the floor, put it on top of the table and switch it on (in either order). Dropping it at
  level 0 puts it under the table, which does not count.
bddl: installing_a_printer/problem0
room: {size: 8, rows: 1, cols: 1}
max_steps: 30
objects: {table: 1, printer: 1}
init:
  - (onfloor printer_0)
goal: (and (ontop printer_0 table_0) (toggled_on printer_0))
variants:
  gen:
    description: adds a basket on the floor, an unpickable obstacle never seen in training.
    objects: {basket: 1}
    init_add:
      - (onfloor basket_0)

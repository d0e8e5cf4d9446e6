"""The small task and catalog files that the malformed-file tests break in one place each."""

from __future__ import annotations

TASK = """\
key: demo
version: 0
description: a demo task
room: {size: 8, rows: 1, cols: 1}
max_steps: 30
objects: {table: 1, printer: 1}
init:
  - (onfloor printer_0)
goal: (and (ontop printer_0 table_0) (toggled_on printer_0))
"""
"""A valid task file: a printer to put on a table and switch on."""
GEN = "variants:\n  gen:\n    description: adds a basket\n    objects: {basket: 1}\n    init_add: [(onfloor basket_0)]\n"
"""A ``gen`` variant to append to :data:`TASK`: one basket more."""
CATALOG = """\
colors: {tan: [210, 180, 140], white: [235, 235, 235]}
categories:
  table:
    furniture: true
    footprint: [3, 2]
    levels: [1]
    contain_levels: []
    color: tan
    id: 1
"""
"""A valid catalog of one category (a table) and two colours."""

key: sorting_books
version: 1
description: >-
  Put the two books and the two hardbacks on top of the shelf (level 2, or inside it at its top level 1; one
  dropped into its bottom level 0 does not count). One of each starts on the floor, the other on the table top.
bddl: sorting_books/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 110
objects: {book: 2, hardback: 2, table: 1, shelf: 1}
init:
  - (onfloor book_0)
  - (onfloor hardback_0)
  - (ontop book_1 table_0)
  - (ontop hardback_1 table_0)
goal: (forall (?b - book hardback) (ontop ?b shelf_0))
changes: >-
  max_steps raised from 80 (the paper's MAX_STEPS) to 110: over 6000 seeds per variant the shortest-path
  knowledge expert needs up to 99 steps (mean 55.8), and the horizon is the next multiple of 10 above 1.1 x
  that worst case, so that every sampled layout can be solved in time (the paper's scripted expert kept only
  the layouts it solved).
  Version 1: a book inside the shelf at its top level (level 1, by drop_in) now counts as on top of it, as in
  the original, whose cell order puts an item at a furniture's own top level above it; version 0 required
  level 2. The knowledge base keeps place_on (a drop at level 2), which satisfies both: drop_in fills a shelf
  cell bottom-up, so only a second book dropped into the same cell reaches level 1.
variants:
  gen:
    description: adds a marker on the floor, a small object never seen in training that stays off the shelf.
    objects: {marker: 1}
    init_add:
      - (onfloor marker_0)

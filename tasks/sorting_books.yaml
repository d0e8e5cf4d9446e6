key: sorting_books
version: 0
description: >-
  Put the two books and the two hardbacks on top of the shelf (level 2; dropping them into the shelf does not
  count). One of each starts on the floor, the other on the table top.
bddl: sorting_books/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 80
objects: {book: 2, hardback: 2, table: 1, shelf: 1}
init:
  - (onfloor book_0)
  - (onfloor hardback_0)
  - (ontop book_1 table_0)
  - (ontop hardback_1 table_0)
goal: (forall (?b - book hardback) (ontop ?b shelf_0))
variants:
  gen:
    description: adds a marker on the floor, a small object never seen in training that stays off the shelf.
    objects: {marker: 1}
    init_add:
      - (onfloor marker_0)

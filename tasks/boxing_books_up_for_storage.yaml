key: boxing_books_up_for_storage
version: 0
description: >-
  Put all five books into the 3x3 box: three lie on the floor and two on top of the shelf. Each box cell holds one
  book, so the agent makes five pick-and-drop_in trips and must pick the shelf books from the shelf top (level 2).
bddl: boxing_books_up_for_storage/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 130
objects: {book: 5, shelf: 1, box: 1}
init:
  - (onfloor book_0)
  - (onfloor book_1)
  - (onfloor book_2)
  - (ontop book_3 shelf_0)
  - (ontop book_4 shelf_0)
goal: (forall (?b - book) (inside ?b box_0))
changes: >-
  The box is 3x3 as in the paper's copy (the original class declares 2x2 and the task resizes it after
  construction); its centre cell can never be faced, so at most 8 of its 9 cells are usable. max_steps raised
  from 110 (the horizon of the paper's ABIL scripts, trainval-put-abil-bc.py; its BC and DT scripts used 100)
  to 130: over 6000 seeds per
  variant the shortest-path knowledge expert needs up to 114 steps (mean 64.9), and the horizon is the next
  multiple of 10 above 1.1 x that worst case, so that every sampled layout can be solved in time (the paper's
  scripted expert kept only the layouts it solved).
variants:
  gen:
    description: >-
      adds a hardback on a third shelf cell (top): a book-like object never seen in training that does not have to
      be boxed.
    objects: {hardback: 1}
    init_add:
      - (ontop hardback_0 shelf_0)

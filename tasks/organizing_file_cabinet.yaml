key: organizing_file_cabinet
version: 1
description: >-
  Put the marker from the chair on top of the table, and put all four documents and both folders into the cabinet
  (which starts closed). Two documents and a folder start on the table top, one folder on the floor, and two
  documents are already inside the cabinet.
bddl: organizing_file_cabinet/problem0
room: {size: 10, rows: 1, cols: 1}
max_steps: 160
objects: {marker: 1, chair: 1, document: 4, table: 1, cabinet: 1, folder: 2}
init:
  - (ontop marker_0 chair_0)
  - (ontop document_0 table_0)
  - (ontop document_2 table_0)
  - (ontop folder_0 table_0)
  - (inside document_1 cabinet_0)
  - (inside document_3 cabinet_0)
  - (onfloor folder_1)
goal: >-
  (and (ontop marker_0 table_0)
       (forall (?d - document folder) (inside ?d cabinet_0)))
changes: >-
  The paper's copy writes document_1 and document_3 into cabinet cells (dims 0 and 1) without flagging them inside,
  so they were visible and reachable in the closed cabinet and had to be picked up and dropped in again. In our
  engine an item in a container's cell is inside it: both documents start inside the closed cabinet, their two
  goal atoms hold from reset, and the agent has four items to put away plus the marker (shorter than in the
  paper). The marker sits on top of the chair (level 2; the paper's dim 1 is the chair's own top dim).
  Version 1: items placed inside the same container at reset use distinct cells, as in the paper's copy
  (version 0 could stack two in one cell: the two documents in 12 of 60 layouts).
variants:
  gen:
    description: adds a book on the floor, a document-like object never seen in training that stays out.
    objects: {book: 1}
    init_add:
      - (onfloor book_0)

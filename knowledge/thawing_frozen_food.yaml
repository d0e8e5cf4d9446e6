task: thawing_frozen_food
description: >-
  Open the refrigerator; take the first fish out and lay it on a free floor cell next to the sink, then the date
  on a free floor cell next to that fish; then a pick-and-place loop for the other fish and the olive (nearest
  first), each dropped next to the sink (and, as the symbolic state says, not next to the date).
provenance: >-
  The pick/place nodes of the ABIL put-away tasks (trainval-put-abil-bc.py) with place_next_to; the paper has no
  ThawingFrozenFood task. fish_0 is the BDDL's fish_1, the one the date must lie next to.
predicates:
  - (handsfree)
  - (open ?r - electric_refrigerator)
  - (inhand ?x - fish olive date)
  - (nextto ?x - fish olive ?s - sink)
  - (nextto ?d - date ?f - fish)
nodes:
  done: >-
    (and (forall (?x - fish olive) (exists (?s - sink) (nextto ?x ?s)))
         (exists (?d - date) (nextto ?d fish_0)))
  closed: (forall (?r - electric_refrigerator) (not (open ?r)))
  carry_date: (exists (?d - date) (inhand ?d))
  holding: (exists (?x - fish olive) (inhand ?x))
  date_next: >-
    (and (handsfree) (exists (?s - sink) (nextto fish_0 ?s)) (not (exists (?d - date) (nextto ?d fish_0))))
  free: (handsfree)
initial: closed
accepting: [done]
edges:
  - from: closed
    to: [free, date_next, done]
    operator: open
    args: (?r - electric_refrigerator)
  - from: free
    to: holding
    operator: pick
    args: (?x - fish olive)
    if: >-
      (and (not (exists (?s - sink) (nextto ?x ?s)))
           (or (= ?x fish_0) (exists (?s - sink) (nextto fish_0 ?s))))
    description: fish_0 first, so the date can join it before the other fish crowd the sink
  - from: holding
    to: [free, date_next, done]
    operator: place_next_to
    args: (?x - fish olive ?s - sink)
  - from: date_next
    to: carry_date
    operator: pick
    args: (?d - date)
  - from: carry_date
    to: [free, done]
    operator: place_next_to
    args: (?d - date ?f - fish)
    if: (= ?f fish_0)
  - from: carry_date
    to: [free, done]
    operator: place_next_to
    args: (?d - date ?f - fish ?g - fish)
    if: (= ?f fish_0)
    add: (nextto ?d ?g)
    description: >-
      fallback when every free cell next to fish_0 also touches another fish (still in a refrigerator cell);
      ?g is an auxiliary variable of the extra effect

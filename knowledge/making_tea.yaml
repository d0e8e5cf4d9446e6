task: making_tea
description: >-
  Slice the lemon, then brew. Open the cabinet, take the knife, open the refrigerator, slice the lemon while
  carrying the knife, put the knife into the nearest open container; take the teapot from the cabinet and put it
  on the stove (opened on the way), drop the tea bag into the stove cell under the teapot, switch the stove on.
provenance: >-
  ABIL MakingTea pick/place nodes with optional opens (trainval-put-abil-bc.py); the knife and the slicing are
  new, since our lemon really starts whole (see tasks/making_tea.yaml).
predicates:
  - (handsfree)
  - (open ?c - cabinet electric_refrigerator stove)
  - (inhand ?x - knife teapot tea_bag)
  - (inside ?k - knife ?c - cabinet electric_refrigerator)
  - (sliced ?l - lemon)
  - (ontop ?t - teapot ?s - stove)
  - (atsamelocation ?b - tea_bag ?t - teapot)
  - (toggled_on ?s - stove)
nodes:
  done: >-
    (forall (?l - lemon) (and (sliced ?l)
      (forall (?t - teapot) (and (exists (?s - stove) (and (ontop ?t ?s) (toggled_on ?s)))
                                 (forall (?b - tea_bag) (atsamelocation ?b ?t))))))
  get_knife: (and (handsfree) (exists (?l - lemon) (not (sliced ?l))))
  cut: (exists (?k - knife) (and (inhand ?k) (exists (?l - lemon) (not (sliced ?l)))))
  stow_knife: (exists (?k - knife) (inhand ?k))
  carry_teapot: (exists (?t - teapot) (inhand ?t))
  carry_tea_bag: (exists (?b - tea_bag) (inhand ?b))
  get_teapot: (forall (?t - teapot) (not (exists (?s - stove) (ontop ?t ?s))))
  get_tea_bag: (exists (?b - tea_bag) (exists (?t - teapot) (not (atsamelocation ?b ?t))))
  brew: (handsfree)
initial: get_knife
accepting: [done]
edges:
  - from: get_knife
    to: get_knife
    operator: open
    args: (?c - cabinet)
  - from: get_knife
    to: cut
    operator: pick
    args: (?k - knife)
    if: (exists (?c - cabinet) (open ?c))
    description: the knife lies in the cabinet, so it must be open
  - from: cut
    to: cut
    operator: open
    args: (?f - electric_refrigerator)
  - from: cut
    to: stow_knife
    operator: slice
    args: (?l - lemon ?k - knife)
    if: (exists (?f - electric_refrigerator) (open ?f))
    description: the lemon lies in the refrigerator, so it must be open
  - from: stow_knife
    to: get_teapot
    operator: place_in
    args: (?k - knife ?c - cabinet electric_refrigerator)
    if: (open ?c)
  - from: get_teapot
    to: carry_teapot
    operator: pick
    args: (?t - teapot)
  - from: carry_teapot
    to: carry_teapot
    operator: open
    args: (?s - stove)
  - from: carry_teapot
    to: get_tea_bag
    operator: place_on
    args: (?t - teapot ?s - stove)
  - from: get_tea_bag
    to: carry_tea_bag
    operator: pick
    args: (?b - tea_bag)
  - from: carry_tea_bag
    to: carry_tea_bag
    operator: open
    args: (?s - stove)
  - from: carry_tea_bag
    to: brew
    operator: place_in
    args: (?b - tea_bag ?s - stove ?t - teapot)
    if: (and (open ?s) (ontop ?t ?s))
    add: (atsamelocation ?b ?t)
    description: into the stove cell under the teapot; ?t is an auxiliary variable of the extra effect
  - from: brew
    to: done
    operator: toggle_on
    args: (?s - stove)

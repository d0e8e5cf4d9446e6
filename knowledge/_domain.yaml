# The shared knowledge domain: predicate signatures and operator schemas. Format and semantics: docs/knowledge.md.
#
# predicates   name -> argument types (item, furniture or object); exactly the engine's vocabulary
#              (minibehavior_abil/spec/vocabulary.py PREDICATE_ARITY, docs/architecture.md section 1).
# operators    STRIPS-like schemas. parameters: a typed variable list (types item, furniture, object);
#              actions: the primitives the operator's behaviour policy may use (always left, right, forward);
#              effect_actions: the primitives that complete it: the operator's effects appear in the step that
#              emits one of them (abduction uses this as evidence); execute: how the generic expert realises it
#              (face the object's cells, or a free floor cell next to it, then one primitive of the given kind);
#              pre: a condition over the symbolic state; add / del: atoms made true / false. In del, variables
#              starting with ?_ match any object ("every atom of this shape"). Atoms a task does not track are
#              ignored, so one schema serves every task.
description: >-
  Pick-and-place, containers, switches and slicing in the Mini-BEHAVIOR grid household.
predicates:
  dusty: [object]
  stained: [object]
  soaked: [object]
  open: [object]
  toggled_on: [object]
  sliced: [object]
  cooked: [object]
  frozen: [object]
  inhand: [item]
  inreach: [object]
  onfloor: [item]
  handsfree: []
  ontop: [item, object]
  inside: [item, furniture]
  under: [item, furniture]
  nextto: [object, object]
  atsamelocation: [object, object]

operators:
  pick:
    description: walk to the item, face it and pick it up from its level (pickup_0/1/2).
    parameters: (?o - item)
    actions: [left, right, forward, pickup_0, pickup_1, pickup_2]
    effect_actions: [pickup_0, pickup_1, pickup_2]
    execute:
      face: ?o
      then: pickup
    pre: (handsfree)
    add: (inhand ?o)
    # the item leaves every placement; items that stood on it fall and are no longer on it
    del: >-
      (handsfree) (onfloor ?o) (ontop ?o ?_) (inside ?o ?_) (under ?o ?_) (ontop ?_ ?o)
      (nextto ?o ?_) (nextto ?_ ?o) (atsamelocation ?o ?_) (atsamelocation ?_ ?o)

  place_on:
    description: carry the item to the target and drop it on top (the first free level above the target).
    parameters: (?o - item ?t - object)
    actions: [left, right, forward, drop_0, drop_1, drop_2]
    effect_actions: [drop_0, drop_1, drop_2]
    execute:
      face: ?t
      then: drop_on
    pre: (inhand ?o)
    add: (ontop ?o ?t) (atsamelocation ?o ?t) (atsamelocation ?t ?o) (handsfree)
    del: (inhand ?o)

  place_in:
    description: carry the item to the container and drop it inside (drop_in; the container must be open).
    parameters: (?o - item ?c - furniture)
    actions: [left, right, forward, drop_in]
    effect_actions: [drop_in]
    execute:
      face: ?c
      then: drop_in
    pre: (inhand ?o)
    add: (inside ?o ?c) (atsamelocation ?o ?c) (atsamelocation ?c ?o) (handsfree)
    del: (inhand ?o)

  place_under:
    description: carry the item to the furniture and drop it below its lowest level (under a table).
    parameters: (?o - item ?f - furniture)
    actions: [left, right, forward, drop_0, drop_1]
    effect_actions: [drop_0, drop_1]
    execute:
      face: ?f
      then: drop_under
    pre: (inhand ?o)
    add: (under ?o ?f) (atsamelocation ?o ?f) (atsamelocation ?f ?o) (handsfree)
    del: (inhand ?o)

  place_next_to:
    description: carry the item to a free floor cell next to the target and drop it on the floor (drop_0).
    parameters: (?o - item ?q - object)
    actions: [left, right, forward, drop_0]
    effect_actions: [drop_0]
    execute:
      face_free_floor_next_to: ?q
      then: drop_0
    pre: (inhand ?o)
    add: (onfloor ?o) (nextto ?o ?q) (nextto ?q ?o) (handsfree)
    del: (inhand ?o)

  open:
    description: walk to the object and open it.
    parameters: (?x - object)
    actions: [left, right, forward, open]
    effect_actions: [open]
    execute:
      face: ?x
      then: open
    pre: (not (open ?x))
    add: (open ?x)

  close:
    description: walk to the object and close it.
    parameters: (?x - object)
    actions: [left, right, forward, close]
    effect_actions: [close]
    execute:
      face: ?x
      then: close
    pre: (open ?x)
    del: (open ?x)

  toggle_on:
    description: walk to the object and switch it on (toggle).
    parameters: (?x - object)
    actions: [left, right, forward, toggle]
    effect_actions: [toggle]
    execute:
      face: ?x
      then: toggle
    pre: (not (toggled_on ?x))
    add: (toggled_on ?x)

  toggle_off:
    description: walk to the object and switch it off (toggle).
    parameters: (?x - object)
    actions: [left, right, forward, toggle]
    effect_actions: [toggle]
    execute:
      face: ?x
      then: toggle
    pre: (toggled_on ?x)
    del: (toggled_on ?x)

  slice:
    description: carrying the slicer, walk to the object and slice it.
    parameters: (?x - item ?k - item)
    actions: [left, right, forward, slice]
    effect_actions: [slice]
    execute:
      face: ?x
      then: slice
    pre: (and (inhand ?k) (not (sliced ?x)))
    add: (sliced ?x)

# The BabyAI suite's knowledge domain: predicate signatures and operator schemas over row slots.
# Format and semantics: docs/knowledge.md; the BabyAI symbols (slots, goals, initial states): docs/babyai.md.
#
# domain       the registered domain (minibehavior_abil/domains.py) whose symbols this domain is checked against:
#              its vocabulary, slot categories, task specs and initial states
#              (minibehavior_abil/babyai/vocabulary.py). Slots: o0, o1, ... are the world-object rows (category
#              thing, key, ball, box, door, or any in a mixture), m0 (m1) the mission's description rows (mission).
# static       predicates fixed for a whole episode (what the mission describes), free at reset: abduction's
#              prior cost of each true atom, so that an atom no evidence decides is taken to be false.
description: >-
  Go to, pick up, open (with a key), drop and put-next-to in the single-room BabyAI levels of the ABIL paper.
domain: babyai
predicates:
  handsfree: []
  inhand: [object]
  open: [object]
  nextto: [object, object]
  matches: [object, token]   # the object fits the mission's description row
  reached: [object, token]   # ... and the agent faces it (go-to missions succeed then)
  fits: [object, token]      # a key of the colour of the door the description names (it opens that door)
static:
  matches: 0.05
  fits: 0.05
operators:
  goto:
    description: walk until facing an object the description names (the effect appears with that move).
    parameters: (?o - object ?m - token)
    actions: [left, right, forward]
    effect_actions: [left, right, forward]
    execute:
      reach: ?o
      then: arrive
    add: (reached ?o ?m)

  pick:
    description: walk to the object, face it and pick it up.
    parameters: (?o - object)
    actions: [left, right, forward, pickup_0]
    effect_actions: [pickup_0]
    execute:
      face: ?o
      then: pickup
    pre: (handsfree)
    add: (inhand ?o)
    del: (handsfree) (nextto ?o ?_) (nextto ?_ ?o)

  drop:
    description: drop the carried object on the free cell ahead (clearing the way).
    parameters: (?o - object)
    actions: [left, right, forward, drop_0]
    effect_actions: [drop_0]
    execute:
      free_cell_ahead: ?o
      then: drop_0
    pre: (inhand ?o)
    add: (handsfree)
    del: (inhand ?o)

  place_next_to:
    description: carry the object to a free cell next to the target and drop it there.
    parameters: (?o - object ?q - object)
    actions: [left, right, forward, drop_0]
    effect_actions: [drop_0]
    execute:
      face_free_floor_next_to: ?q
      then: drop_0
    pre: (inhand ?o)
    add: (nextto ?o ?q) (nextto ?q ?o) (handsfree)
    del: (inhand ?o)

  toggle:
    description: walk to the door and toggle it open (a locked door opens with its key in hand).
    parameters: (?d - object)
    actions: [left, right, forward, toggle]
    effect_actions: [toggle]
    execute:
      face: ?d
      then: toggle
    pre: (not (open ?d))
    add: (open ?d)

# Object catalog: every category used by the twenty Mini-BEHAVIOR tasks (the ABIL paper's fifteen, then the
# original's five others, appended at the end so category ids stay stable) and by their Gen distractors.
# Contract: docs/architecture.md section 2.1. Sources: minibehavior_original.md section 1.5 and
# minibehavior_more_tasks.md section 6 (StanfordVL mini_behavior/objects.py, utils/object_properties.json,
# utils/object_actions.json).
#
# Fields of a category:
#   id              the category's number in observations (the `category` column of the object rows and the type
#                   channels of the grid encoding), 1..127, unique. Ids are append-only: a new category takes the
#                   next free id and no id is ever changed or reused, so adding a category changes no other
#                   task's observations (a file-order index would shift every category after it).
#   furniture       true for furniture (multi-cell, fixed in place), false for items (1x1, can be carried).
#   footprint       [width (x extent), height (y extent)] in cells; furniture only. Items are always [1, 1], so
#                   the field is omitted for them.
#   levels          furniture only: the vertical levels (0 = floor, 1 = middle, 2 = top) the piece occupies in every
#                   cell it covers. An item can rest in a cell at a level the furniture does not occupy; an item
#                   `ontop` the furniture sits at the level just above max(levels); an item `under` it at a level
#                   below min(levels) (only the table has one).
#   contain_levels  furniture only: the levels that hold items *inside* it (drop_in target levels, filled bottom-up);
#                   always a subset of `levels`. Empty: not a container.
#   walkable        furniture only: the agent may stand on an empty cell of it (only the bed).
#   color           render colour: a name from the `colors:` table below. Colours are not part of the observation.
#   abilities       the ability states (booleans, all false unless the task's init sets them) the category has,
#                   a subset of: dusty, stained, soaked, open, toggled_on, sliced, cooked, frozen. Mapped from the
#                   original property names: dustyable->dusty, stainable->stained, soakable->soaked,
#                   openable->open, toggleable->toggled_on, sliceable->sliced, cookable->cooked, freezable->frozen.
#   actions         the primitive actions that may target this category, a subset of: pickup, drop, drop_in (it can
#                   be picked up / dropped / dropped into a container), toggle, open, close, slice, cook (it can be
#                   switched, opened, closed, sliced, cooked). Empty: a static object (e.g. the Gen basket).
#   roles           what the category does in the generic dynamics (omitted for items without a role):
#                     cleaner       at the same location as a dusty object, makes it not dusty (broom, rag,
#                                   scrub_brush, towel);
#                     scrubber      while soaked, at the same location as a stained object, makes it not stained;
#                     water_source  while toggled on, soaks every object at its location;
#                     slicer        carried, enables `slice` on a sliceable object in front;
#                     heat_source   toggled on, with `cookware` carried, enables `cook`;
#                     cold_source   items inside it are frozen;
#                     cookware      carried, enables `cook` next to a toggled-on heat_source.
#   The original's non-boolean "properties" cleaningTool, slicer, heatSource, coldSource, waterSource are roles here,
#   not abilities.

# Render colours, name: [red, green, blue] (0-255). A category's `color` names one of them; a new colour is a new
# line here. Glyphs are not listed per category: within one colour, categories take the renderer's glyphs
# (circle, square, diamond, ring, plus, bar, then the same with a light outline) in the order of their ids, so a
# new category never changes an existing one's look. minigrid's six first, with minigrid's values; then the
# household colours; then one per category of the five tasks appended at the end, so each of those looks distinct.
colors:
  red: [255, 0, 0]
  green: [0, 255, 0]
  blue: [0, 0, 255]
  purple: [112, 39, 195]
  yellow: [255, 255, 0]
  grey: [100, 100, 100]
  orange: [255, 140, 0]
  white: [235, 235, 235]
  brown: [140, 80, 35]
  pink: [255, 150, 200]
  tan: [210, 180, 140]
  l_blue: [150, 205, 255]
  l_green: [150, 230, 140]
  black: [25, 25, 25]
  beige: [225, 205, 160]
  gold: [240, 190, 40]
  khaki: [175, 165, 80]
  lavender: [195, 165, 235]
  maroon: [115, 25, 45]
  olive: [110, 120, 30]
  teal: [0, 135, 135]
  cream: [255, 245, 200]
  lime: [170, 240, 30]
  crimson: [200, 15, 50]
  magenta: [225, 40, 160]
  navy: [25, 40, 125]
  coral: [255, 115, 85]
  indigo: [85, 45, 165]
  cyan: [0, 220, 235]
  plum: [130, 55, 110]
  slate: [95, 115, 140]

categories:
  # ------------------------------------------------------------------------------------------------ furniture
  ashcan:
    id: 1
    furniture: true
    footprint: [1, 1]
    levels: [0, 1, 2]
    contain_levels: [0, 1, 2]
    walkable: false
    color: blue
    abilities: [dusty, stained]
    actions: []
    roles: []
  bed:
    id: 2
    furniture: true
    footprint: [3, 2]
    levels: [0]
    contain_levels: []
    walkable: true
    color: purple
    abilities: [dusty, stained]
    actions: []
    roles: []
  box:
    id: 3
    furniture: true
    footprint: [3, 3]          # 2x2 in the original class; BoxingBooks (its only user) resizes it to 3x3
    levels: [0]
    contain_levels: [0]
    walkable: false
    color: tan
    abilities: [dusty]
    actions: []
    roles: []
  bucket:
    id: 4
    furniture: true
    footprint: [1, 2]
    levels: [0]
    contain_levels: [0]
    walkable: false
    color: l_blue
    abilities: [dusty, stained]
    actions: []
    roles: []
  cabinet:
    id: 5
    furniture: true
    footprint: [2, 3]
    levels: [0, 1, 2]
    contain_levels: [0, 1, 2]
    walkable: false
    color: brown
    abilities: [dusty, stained, open]
    actions: [open, close]
    roles: []
  car:
    id: 6
    furniture: true
    footprint: [3, 2]
    levels: [0, 1]
    contain_levels: [0]
    walkable: false
    color: blue
    abilities: [dusty, stained, open]
    actions: [open, close]
    roles: []
  chair:
    id: 7
    furniture: true
    footprint: [1, 1]
    levels: [0, 1]
    contain_levels: []
    walkable: false
    color: brown
    abilities: [dusty, stained]
    actions: []
    roles: []
  countertop:
    id: 8
    furniture: true
    footprint: [3, 2]
    levels: [0]
    contain_levels: []
    walkable: false
    color: tan
    abilities: [dusty, stained]
    actions: []
    roles: []
  electric_refrigerator:
    id: 9
    furniture: true
    footprint: [2, 3]
    levels: [0, 1, 2]
    contain_levels: [0, 1, 2]
    walkable: false
    color: l_blue
    abilities: [dusty, stained, open]
    actions: [open, close]
    roles: [cold_source]
  shelf:
    id: 10
    furniture: true
    footprint: [2, 3]
    levels: [0, 1]
    contain_levels: [0, 1]
    walkable: false
    color: brown
    abilities: [dusty, stained]
    actions: []
    roles: []
  sink:
    id: 11
    furniture: true
    footprint: [2, 2]
    levels: [0]
    contain_levels: [0]
    walkable: false
    color: blue
    abilities: [dusty, stained, toggled_on]
    actions: [toggle]
    roles: [water_source]
  sofa:
    id: 12
    furniture: true
    footprint: [3, 2]
    levels: [0]
    contain_levels: []
    walkable: false
    color: red
    abilities: [dusty, stained]
    actions: []
    roles: []
  stove:
    id: 13
    furniture: true
    footprint: [3, 2]
    levels: [0, 1]
    contain_levels: [0]
    walkable: false
    color: grey
    abilities: [dusty, stained, open, toggled_on]
    actions: [toggle, open, close]
    roles: [heat_source]
  table:
    id: 14
    furniture: true
    footprint: [3, 2]
    levels: [1]                # level 0 under the table is free (an item can lie under it)
    contain_levels: []
    walkable: false
    color: tan
    abilities: [dusty, stained]
    actions: []
    roles: []

  # ------------------------------------------------------------------------------------------------ items
  # Colours are a rendering choice (the original draws every item as a white icon); none is black, the floor colour.
  apple:
    id: 15
    furniture: false
    abilities: [cooked, frozen, sliced]
    actions: [pickup, drop, drop_in, slice, cook]
    color: red
  basket:
    id: 16
    furniture: false
    abilities: [dusty, stained]
    actions: []                # absent from object_actions.json: it cannot be picked up (a static obstacle)
    color: orange
  book:
    id: 17
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: white
  carton:
    id: 18
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: brown
  document:
    id: 19
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: white
  folder:
    id: 20
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: yellow
  gym_shoe:
    id: 21
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: l_blue
  hammer:
    id: 22
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: red
  hamburger:
    id: 23
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in, cook]
    color: brown
  hardback:
    id: 24
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: red
  kettle:
    id: 25
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: grey
  knife:
    id: 26
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: grey
    roles: [slicer]
  lemon:
    id: 27
    furniture: false
    abilities: [cooked, frozen, sliced]
    actions: [pickup, drop, drop_in, slice, cook]
    color: yellow
  marker:
    id: 28
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: purple
  necklace:
    id: 29
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: yellow
  notebook:
    id: 30
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: l_green
  package:
    id: 31
    furniture: false
    abilities: [dusty, open]
    actions: [pickup, drop, drop_in, open, close]
    color: brown
  pan:
    id: 32
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: purple
    roles: [cookware]
  plate:
    id: 33
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: white
  plywood:
    id: 34
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: tan
  pot_plant:
    id: 35
    furniture: false
    abilities: [soaked]
    actions: [pickup, drop, drop_in]
    color: green
  printer:
    id: 36
    furniture: false
    abilities: [dusty, toggled_on]
    actions: [pickup, drop, drop_in, toggle]
    color: grey
  rag:
    id: 37
    furniture: false
    abilities: [stained, soaked]
    actions: [pickup, drop, drop_in]
    color: pink
    roles: [cleaner, scrubber]
  saw:
    id: 38
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: grey
  scrub_brush:
    id: 39
    furniture: false
    abilities: [dusty, stained, soaked]
    actions: [pickup, drop, drop_in]
    color: l_green
    roles: [cleaner, scrubber]
  shoe:
    id: 40
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: brown
  soap:
    id: 41
    furniture: false
    abilities: []
    actions: [pickup, drop, drop_in]
    color: l_green
  sock:
    id: 42
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: pink
  tea_bag:
    id: 43
    furniture: false
    abilities: [dusty, stained, soaked]
    actions: [pickup, drop, drop_in]
    color: l_green
  teapot:
    id: 44
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: orange
  towel:
    id: 45
    furniture: false
    abilities: [stained, soaked]
    actions: [pickup, drop, drop_in]
    color: white
    roles: [cleaner, scrubber]

  # ---------------------------------------------------- the five other Mini-BEHAVIOR tasks (appended: ids are stable)
  # Sources: minibehavior_more_tasks.md section 6 (the original's object_properties.json / object_actions.json).
  bin:
    id: 46
    furniture: true
    footprint: [1, 1]
    levels: [0, 1, 2]
    contain_levels: [0, 1, 2]
    walkable: false
    color: slate
    abilities: [dusty, stained]
    actions: []
    roles: []
  oatmeal:
    id: 47
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in]
    color: beige
  chip:
    id: 48
    furniture: false
    abilities: [cooked]
    actions: [pickup, drop, drop_in, cook]
    color: gold
  vegetable_oil:
    id: 49
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in, cook]
    color: khaki
  sugar:
    id: 50
    furniture: false
    abilities: [cooked]
    actions: [pickup, drop, drop_in]
    color: lavender
  date:
    id: 51
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in, cook]
    color: maroon
  olive:
    id: 52
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in, cook]
    color: olive
  fish:
    id: 53
    furniture: false
    abilities: [cooked, frozen]
    actions: [pickup, drop, drop_in, cook]
    color: teal
  candle:
    id: 54
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: cream
  lettuce:
    id: 55
    furniture: false
    abilities: [frozen]
    actions: [pickup, drop, drop_in]
    color: lime
  tomato:
    id: 56
    furniture: false
    abilities: [cooked, frozen, sliced]
    actions: [pickup, drop, drop_in, slice, cook]
    color: crimson
  radish:
    id: 57
    furniture: false
    abilities: [cooked, frozen, stained]
    actions: [pickup, drop, drop_in, cook]
    color: magenta
  carving_knife:
    id: 58
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: navy
    roles: [slicer]
  broom:
    id: 59
    furniture: false
    abilities: [dusty]
    actions: [pickup, drop, drop_in]
    color: coral
    roles: [cleaner]
  dustpan:
    id: 60
    furniture: false
    abilities: [dusty, stained]
    actions: [pickup, drop, drop_in]
    color: indigo
  blender:
    id: 61
    furniture: false
    abilities: [dusty, stained, toggled_on]
    actions: [pickup, drop, drop_in, toggle]
    color: cyan
  casserole:
    id: 62
    furniture: false
    abilities: [cooked, frozen, stained]
    actions: [pickup, drop, drop_in, cook]
    color: plum

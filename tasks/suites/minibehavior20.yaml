suite: minibehavior20
version: 0
description: >-
  All twenty Mini-BEHAVIOR household tasks: the ABIL paper's fifteen (KDD 2025, arXiv 2411.18201) with its
  parameters, and the original's five others (storing_food, thawing_frozen_food, setting_up_candles,
  preparing_salad, cleaning_up_the_kitchen_only) with horizons chosen by the same rule.
  basic: train and evaluate on the Basic layouts; gen: train on Basic, evaluate with one distractor object never
  seen in training; compositional: train with one object, evaluate with more (Open 1 -> 2, 3 packages;
  Throw 1 -> 2, 3 hamburgers; Store 4 -> 8 food items; Candles 2 -> 3 per table).
tasks:
  - boxing_books_up_for_storage
  - cleaning_a_car
  - cleaning_up_the_kitchen_only
  - cleaning_shoes
  - collect_misplaced_items
  - installing_a_printer
  - laying_wood_floors
  - making_tea
  - moving_boxes_to_storage
  - opening_packages
  - organizing_file_cabinet
  - preparing_salad
  - putting_away_dishes_after_cleaning
  - setting_up_candles
  - sorting_books
  - storing_food
  - thawing_frozen_food
  - throwing_away_leftovers
  - washing_pots_and_pans
  - watering_houseplants
splits:
  basic: {train: base, eval: [base]}
  gen: {train: base, eval: [gen]}
  compositional:
    tasks: [opening_packages, throwing_away_leftovers, storing_food, setting_up_candles]
    train: {opening_packages: n1, throwing_away_leftovers: n1, storing_food: n1, setting_up_candles: n2}
    eval:
      opening_packages: [base, n3]
      throwing_away_leftovers: [n2, base]
      storing_food: [base]
      setting_up_candles: [base]
methods: [bc, dt, abil-bc, abil-dt]
diagnostics: [abil-oracle, expert]
seeds:
  # Demonstration episode i of learner seed s uses env seed demos + s * stride + i; evaluation episode j
  # uses eval + j for every method and seed (paired comparison). The loader checks the ranges never overlap.
  demos: 0
  stride: 1000000
  eval: 1000000000
presets:
  default:
    description: >-
      100 demonstrations, 20 evaluation episodes per variant, 2 seeds, learners trained to convergence (epochs
      with early stopping on held-out demonstrations, the learners' defaults, as in the paper preset)
    demos: 100
    eval_episodes: 20
    seeds: [0, 1]
  paper:
    description: the paper's protocol (1,000 demonstrations, 100 evaluation episodes, 3 seeds)
    demos: 1000
    eval_episodes: 100
    seeds: [0, 1, 2]
  smoke:
    description: a seconds-long end-to-end check (CI)
    demos: 4
    eval_episodes: 3
    seeds: [0]
    tasks: [installing_a_printer, opening_packages]
    learners:
      bc: {max_epochs: 2}
      dt: {max_epochs: 2}
      abil-bc: {max_epochs: 2, perception_max_epochs: 2, rounds: 1}
      abil-dt: {max_epochs: 2, perception_max_epochs: 2, rounds: 1}

suite: minibehavior
version: 0
description: >-
  The fifteen Mini-BEHAVIOR household tasks with the ABIL paper's parameters (KDD 2025, arXiv 2411.18201).
  basic: train and evaluate on the Basic layouts; gen: train on Basic, evaluate with one distractor object never
  seen in training; compositional: train with one object, evaluate with more (Open 1 -> 2, 3 packages;
  Throw 1 -> 2, 3 hamburgers).
tasks:
  - boxing_books_up_for_storage
  - cleaning_a_car
  - cleaning_shoes
  - collect_misplaced_items
  - installing_a_printer
  - laying_wood_floors
  - making_tea
  - moving_boxes_to_storage
  - opening_packages
  - organizing_file_cabinet
  - putting_away_dishes_after_cleaning
  - sorting_books
  - throwing_away_leftovers
  - washing_pots_and_pans
  - watering_houseplants
splits:
  basic: {train: base, eval: [base]}
  gen: {train: base, eval: [gen]}
  compositional:
    tasks: [opening_packages, throwing_away_leftovers]
    train: {opening_packages: n1, throwing_away_leftovers: n1}
    eval: {opening_packages: [base, n3], throwing_away_leftovers: [n2, base]}
  data_efficiency:
    # success against the number of demonstrations (the paper's data-efficiency figure); the 1000-demonstration
    # runs are the paper preset's basic runs (same jobs, reused from the cache)
    tasks: [making_tea, sorting_books, putting_away_dishes_after_cleaning]
    train: base
    eval: [base]
    demos: [50, 100, 300, 1000]
  kb_robustness:
    description: >-
      how much ABIL loses when its knowledge base is wrong: the learners abduce and act with a perturbed KB
      (knowledge/_perturbations.yaml; the learner seed is the perturbation seed), the demonstrations still come
      from the expert with the correct one; BC is the knowledge-free reference. Runs only when asked:
      `abil-bench run --preset robustness` or `--splits kb_robustness` (docs/knowledge_robustness.md).
    tasks: [installing_a_printer, laying_wood_floors, putting_away_dishes_after_cleaning, making_tea,
            collect_misplaced_items]
    train: base
    eval: [base]
    methods: [abil-bc, abil-dt, abil-oracle, bc]
    perturbations: {severities: [1, 2]}
    on_request: true
  paper_ledger:
    description: >-
      each difference from the paper, measured (issue 31; docs/paper_switches.md): every method trained once
      per config variant, each switch moved from ours to the paper's one at a time and all together, evaluated
      on Basic and Gen. A variant is trained only for the methods whose config has its switch (grounding: the
      ABIL methods; action_set: BC and DT). The horizon needs no variant: every row's paper_horizon_success is
      its success at the paper's MAX_STEPS from the same episodes. Runs only when asked:
      `abil-bench run --preset ledger`.
    train: base
    eval: [base, gen]
    methods: [bc, dt, abil-bc, abil-dt]
    configs:
      ours: {}
      inputs: {inputs: raw}
      recipe: {recipe: paper}
      action_set: {action_set: paper}
      grounding: {grounding: observed}
      paper: {inputs: raw, recipe: paper, action_set: paper, grounding: observed}
    on_request: true
methods: [bc, dt, abil-bc, abil-dt]
# The preset whose rows are leaderboard/minibehavior.csv (the paper's protocol); every other preset writes its own
# leaderboard/minibehavior-<preset>.csv, so a smoke or default run never changes a protocol number.
protocol: paper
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
      a quick, honest approximation of the paper protocol, aiming at 30 minutes on a 2-core CPU (measured at
      2f89efe: 28 min for its 68 jobs with --jobs 2; benchmarks/suite_time.md):
      100 demonstrations, 20 evaluation episodes per variant, 1 seed, learners trained to convergence (epochs
      with early stopping on held-out demonstrations, the learners' defaults); no data-efficiency split
    demos: 100
    eval_episodes: 20
    seeds: [0]
    minutes: 28  # measured: 28 min 19 s for all 68 jobs at 2f89efe with --jobs 2 on a quiet machine; target 30
    splits: [basic, gen, compositional]
  robustness:
    description: >-
      the kb_robustness split at the default preset's budget (learners trained to convergence, their defaults)
      with 3 seeds (hours on a 2-core CPU: about 300 ABIL trainings)
    demos: 100
    eval_episodes: 20
    seeds: [0, 1, 2]
    splits: [kb_robustness]
    learners:
      abil-oracle: {rounds: 1}
  robustness_check:
    description: >-
      a bounded end-to-end check of kb_robustness (preliminary: 2 tasks, 1 seed, 20 demonstrations, 10
      evaluation episodes, shortened training; ABIL-DT left out)
    demos: 20
    eval_episodes: 10
    seeds: [0]
    tasks: [installing_a_printer, making_tea]
    methods: [abil-bc, abil-oracle, bc]
    splits: [kb_robustness]
    learners:
      bc: {max_epochs: 20, min_epoch_steps: 5}
      abil-bc: {max_epochs: 20, perception_max_epochs: 20, rounds: 2, max_rounds: 2, restarts: 0, min_epoch_steps: 5}
      abil-oracle: {max_epochs: 20, rounds: 1, min_epoch_steps: 5}
  paper:
    description: >-
      the paper's protocol: 1,000 demonstrations, 100 evaluation episodes, 3 seeds, learners trained to
      convergence, plus the data-efficiency split (50, 100, 300 and 1,000 demonstrations on three tasks)
    demos: 1000
    eval_episodes: 100
    seeds: [0, 1, 2]
    minutes: 405  # measured at 2f89efe: 48,541 s of job time for its 312 jobs / 2 workers (suite_time.md); target 120
  ledger:
    description: >-
      the paper_ledger split at the paper protocol's budget (1,000 demonstrations, 100 evaluation episodes) with
      one learner seed (add seeds with --seeds 0,1,2 where an effect is under 0.1): 300 jobs, 20 per task
    demos: 1000
    eval_episodes: 100
    seeds: [0]
    splits: [paper_ledger]
    # extrapolated, not measured: the paper preset's mean job time (155 s at 2f89efe) for the 180 jobs of the
    # converged variants, about four times that for the 120 jobs of the paper recipe (50 fixed epochs at batch
    # 32; a smoke-sized ratio in docs/paper_switches.md), over 2 workers
    minutes: 1080
  smoke:
    description: a seconds-long end-to-end check (CI)
    demos: 4
    eval_episodes: 3
    seeds: [0]
    # measured: 14.5 s for its 12 jobs with --jobs 2 on a quiet 2-core machine (issue 27; 3 was announced),
    # 46 to 79 s with about seven other processes on the same 2 cores
    minutes: 0.25
    tasks: [installing_a_printer, opening_packages]
    splits: [basic, gen, compositional]
    learners:
      bc: {max_epochs: 2, min_epoch_steps: 1}
      dt: {max_epochs: 2, min_epoch_steps: 1}
      # a seconds-long budget: one round, no extra rounds or fresh starts of perception (AbilConfig.restarts)
      abil-bc: {max_epochs: 2, perception_max_epochs: 2, rounds: 1, max_rounds: 1, restarts: 0, min_epoch_steps: 1}
      abil-dt: {max_epochs: 2, perception_max_epochs: 2, rounds: 1, max_rounds: 1, restarts: 0, min_epoch_steps: 1}

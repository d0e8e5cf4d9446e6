suite: babyai
version: 0
description: >-
  The ABIL paper's BabyAI experiments (KDD 2025, arXiv 2411.18201) on minigrid's own BabyAI machinery: six
  single-room 7x7 levels (tasks/babyai/), Basic and Gen, the paper's 30-step cap, BabyAIBot demonstrations.
  basic: train and evaluate on Basic; gen: train on Basic, evaluate on Gen (Goto/Pickup 4 -> 8 objects,
  Open 4 -> 8 doors, Unlock 2 -> 3 door/key pairs, Put + a key); compositional: train on the pickup and
  open-with-key-held halves (tasks/babyai/pickup_open.yaml), evaluate on each and on Basic Unlock.
  Differences from the paper: docs/babyai.md.
domain: babyai  # the code that interprets these tasks: minibehavior_abil/domains.py (docs/architecture.md)
tasks: [gotosingle, goto, pickup, open, put, unlock, pickup_open]
splits:
  basic:
    tasks: [gotosingle, goto, pickup, open, put, unlock]
    train: base
    eval: [base]
  gen:
    tasks: [goto, pickup, open, put, unlock]
    train: base
    eval: [gen]
  compositional:
    tasks: [pickup_open]
    train: base
    eval: [pickup, open, unlock]
# The preset whose rows are leaderboard/babyai.csv (the paper's protocol); every other preset writes its own
# leaderboard/babyai-<preset>.csv.
protocol: paper
methods: [bc, dt, abil-bc, abil-dt]
diagnostics: [bot, abil-oracle]
seeds:
  demos: 0
  stride: 1000000
  eval: 1000000000
presets:
  default:
    description: >-
      200 demonstrations, 50 evaluation episodes per variant, 2 seeds, the learners' own training budgets
      (epochs to convergence); 56 jobs, 10 min 22 s with --jobs 2 on an idle 2-core CPU (measured at 64cb6b5)
    demos: 200
    eval_episodes: 50
    seeds: [0, 1]
    minutes: 11  # measured, 2 workers (docs/babyai.md, section 9)
  paper:
    description: >-
      the paper's protocol (1,000 demonstrations, 100 evaluation episodes, 3 seeds); 84 jobs, 30 min 10 s
      with --jobs 2 on an idle 2-core CPU (measured at 64cb6b5)
    demos: 1000
    eval_episodes: 100
    seeds: [0, 1, 2]
    minutes: 31  # measured, 2 workers (docs/babyai.md, section 9)
    learners:
      # One set-attention block lets BC compare the object rows with the mission rows; chosen on validation
      # seeds at 1,000 demonstrations (docs/babyai.md, section 9), where it is better on 9 of 10 cells. At 200
      # (the default preset) it is worse, so only this preset sets it.
      bc: {layers: 1}
  smoke:
    description: a seconds-long end-to-end check (CI)
    demos: 4
    eval_episodes: 3
    seeds: [0]
    tasks: [goto, pickup_open]
    learners:
      bc: {max_epochs: 2}
      dt: {max_epochs: 2}
      abil-bc: {max_epochs: 2, perception_max_epochs: 2, rounds: 1, max_rounds: 1, restarts: 0}
      abil-dt: {max_epochs: 2, perception_max_epochs: 2, rounds: 1, max_rounds: 1, restarts: 0}
      abil-oracle: {max_epochs: 2}

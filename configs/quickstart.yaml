# The quickstart: Russell & Norvig's stochastic 4x3 grid world (the report's Figure 4) solved
# by Q-value iteration. Run it with:  build/release/marl-run configs/quickstart.yaml
experiment:
  name: quickstart
  seed: 0
environment:
  type: gridworld
  map: maps/4x3.txt      # relative to this file's folder
  slip: 0.2              # 0.8 intended direction, 0.1 to each side
  step_reward: -0.04
  goal_reward: 1.0
  pit_reward: -1.0
  start: map
  max_steps: 100
algorithm:
  type: value_iteration
  gamma: 0.99
  eta: 1.0e-6
  max_iterations: 1000
evaluation:
  episodes: 200
  every: 1

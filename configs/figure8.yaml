# Report Figure 8: the 3x4 grid world solved by tabular Q-value iteration with discount 0.8.
experiment:
  name: figure8
  seed: 1
environment:
  type: gridworld
  map: maps/4x3.txt
  slip: 0.2
  step_reward: -0.04
  start: map
  max_steps: 100
algorithm:
  type: value_iteration
  gamma: 0.8
  eta: 1.0e-6
  max_iterations: 1000
evaluation:
  episodes: 1000
  every: 1

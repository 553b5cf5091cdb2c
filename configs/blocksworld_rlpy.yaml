# RLPy's BlocksWorld: 6 blocks, 30% noise, +1 at the goal tower, -0.001 otherwise, gamma 1, all
# blocks on the table at the start, 1000-step episodes.
experiment: {name: blocksworld_rlpy, seed: 0}
environment:
  type: blocksworld
  variant: rlpy
  blocks: 6
  drop: 0.3
  goal_reward: 1.0
  step_reward: -0.001
  start: "0 | 1 | 2 | 3 | 4 | 5"
  max_steps: 1000
algorithm: {type: value_iteration, gamma: 1.0, eta: 1.0e-9, max_iterations: 100000}
evaluation: {episodes: 1000}

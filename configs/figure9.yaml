# Report Figure 9: the 3x4 grid world by tabular trajectory-based value iteration (the setting of
# Figure 8: gamma 0.8). Plot it against configs/figure8.yaml on the backups or model_calls axis.
experiment: {name: figure9, seed: 1}
environment:
  type: gridworld
  map: maps/4x3.txt
  slip: 0.2
  step_reward: -0.04
algorithm:
  type: tbvi
  gamma: 0.8
  representation: tabular
evaluation: {episodes: 1000, every: 1}

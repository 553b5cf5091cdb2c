# Report Figure 14: the same with a smaller network, 4 -> 32 -> 24 -> 25, 1,577 parameters:
# 11.9% of the tabular representation (529 joint states x 25 joint actions = 13,225), under the
# report's 15%. Converged within 0.01 of V*(start) = 0.3277.
experiment: {name: figure14, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 100000
  learning_starts: 1000
  batch_size: 32
  epochs: 1
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.1
  tolerance: 0.01
network:
  layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]
optimizer: {type: adam, learning_rate: 0.001, decay_steps: 100000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

# Report Figure 13: DQN on 2-agent 5x5 Rendezvous with a deep network (4 -> 64 -> 64 -> 25,
# 6,105 parameters, 46% of the tabular 13,225), 100k steps; converged when the exact value of
# the greedy policy stays within 0.01 of V*(start) = 0.3277 (3%).
experiment: {name: figure13, seed: 0}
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
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 100000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

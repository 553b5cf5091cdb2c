# DQN on the 4x3 grid world, from the (row, col) state. Converged when the exact discounted value
# of the greedy policy from the start stays within 0.01 (2%) of V*(start) = 0.501.
experiment: {name: dqn_gridworld, seed: 0}
environment:
  type: gridworld
  map: maps/4x3.txt
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 30000
  learning_starts: 500
  batch_size: 64
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.16667
  tolerance: 0.01
network:
  layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 30000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

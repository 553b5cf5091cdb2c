# DQN on the 4x3 grid world, from the (row, col) state; the value-iteration optimum is the
# reference for steps_to_convergence.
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
  epsilon_decay_steps: 5000
  tolerance: 0.01
network:
  layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

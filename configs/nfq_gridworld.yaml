# Neural fitted Q iteration on the 4x3 grid world from the (row, col) state.
experiment: {name: nfq_gridworld, seed: 0}
environment:
  type: gridworld
  map: maps/4x3.txt
algorithm:
  type: nfq
  gamma: 0.95
  iterations: 20
  episodes_per_iteration: 20
  epsilon: 0.2
  fit_epochs: 20
  batch_size: 64
network:
  layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
optimizer: {type: adam, learning_rate: 0.001}
evaluation: {episodes: 200}

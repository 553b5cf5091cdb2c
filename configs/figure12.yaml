# Base of the report's Figure 12 (batch size / memory size / epochs on the multi-agent grid
# world): the Figure 14 learner on 2-agent Rendezvous for 50k steps. The sweep
# configs/sweeps/figure12.yaml sets the report's four rows; the rate decays over all updates
# (steps x epochs), set per row there.
experiment: {name: figure12, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 50000
  learning_starts: 1000
  batch_size: 32
  epochs: 10
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.2
  tolerance: 0.02
network:
  layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 500000, final_learning_rate: 0.00002}
replay: {capacity: 128}
evaluation: {episodes: 200, every: 1000}

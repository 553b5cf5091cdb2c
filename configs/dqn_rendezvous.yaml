# DQN on 2-agent 5x5 Rendezvous, centralized over the 25 joint actions, from the agents'
# (row, col) positions; the value-iteration optimum is the reference (report Figures 13-14).
experiment: {name: dqn_rendezvous, seed: 0}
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
  epsilon_decay_steps: 10000
  tolerance: 0.01
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
replay: {capacity: 128}
evaluation: {episodes: 200, every: 1000}

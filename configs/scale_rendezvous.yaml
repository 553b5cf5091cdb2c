# Team size against cost on 10x10 Rendezvous (configs/maps/rendezvous10x10.txt): the agents start
# together and must all meet on one point. The scale sweeps (configs/sweeps/scale_*.yaml) run
# n = 2, 4, 8 agents with this budget; a single evaluation at the end, so the wall time is the
# learner's and the environment's.
experiment: {name: scale_rendezvous, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous10x10.txt
  agents: 2
  view_radius: 3
  max_steps: 100
algorithm:
  type: vdn
  # A study of cost: at n = 4 the exact optimum (factored value iteration over 6.6e7 joint
  # states, 2 GB) would cost more than the learning it judges.
  reference: none
  gamma: 0.95
  total_steps: 30000
  learning_starts: 1000
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.33333
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
replay: {capacity: 30000}
evaluation: {episodes: 50, every: 30000}

# Report Figures 16-17: prioritized replay (proportional, sum tree) on the short Rendezvous
# setting of configs/dqn_rendezvous.yaml; beta anneals from 0.4 to 1 over the run's 39k updates.
# The sweeps configs/sweeps/figure16.yaml (alpha) and figure17.yaml (uniform against
# prioritized) run it over 10 seeds.
experiment: {name: figure16, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 40000
  learning_starts: 1000
  batch_size: 32
  epochs: 1
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.25
  tolerance: 0.02
network:
  layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]
optimizer: {type: adam, learning_rate: 0.001, decay_steps: 40000, final_learning_rate: 0.00002}
replay: {capacity: 10000, prioritized: true, alpha: 0.6, beta0: 0.4, beta_steps: 39000}
evaluation: {episodes: 200, every: 1000}

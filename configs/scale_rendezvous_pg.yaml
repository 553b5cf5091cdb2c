# The factorized actor-critic (decentralized) in the Rendezvous scale sweep of
# configs/scale_rendezvous.yaml.
experiment: {name: scale_rendezvous_pg, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous10x10.txt
  agents: 2
  view_radius: 3
  max_steps: 100
algorithm:
  type: policy_gradient
  # A study of cost: at n = 4 the exact optimum (factored value iteration over 6.6e7 joint
  # states, 2 GB) would cost more than the learning it judges.
  reference: none
  gamma: 0.95
  total_steps: 30000
  rollout_steps: 256
  gae_lambda: 0.95
  clip: 0.1
  entropy_coef: 0.05
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
evaluation: {episodes: 50, every: 30000}

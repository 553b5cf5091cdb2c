# The factorized actor-critic (decentralized) in the UAV scale sweep of configs/scale_uav.yaml.
experiment: {name: scale_uav_pg, seed: 0}
environment:
  type: uav_team
  vehicles: vehicles.yaml
  team: multirotor,helicopter
  rows: 4
  cols: 4
  cell_size: 100
  sensor_radius: 60
  decision_seconds: 10
  max_decisions: 40
  start_jitter: 10
algorithm:
  type: policy_gradient
  gamma: 0.95
  total_steps: 10000
  rollout_steps: 256
  gae_lambda: 0.95
  clip: 0.1
  entropy_coef: 0.01
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
evaluation: {episodes: 10, every: 10000}

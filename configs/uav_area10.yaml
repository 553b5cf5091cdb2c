# The surveillance mission at the report's scale: a mixed team over a 10 x 10 area of 100 m
# cells, learned by VDN on feature vectors. configs/sweeps/uav_area10*.yaml set the team to 2,
# 4 and 8 vehicles and run VDN, the joint-action DQN where its output layer fits, the scripted
# patrol and the random policy over three seeds (configs/uav_area10_patrol.yaml).
experiment: {name: uav_area10, seed: 0}
environment:
  type: uav_team
  vehicles: vehicles.yaml
  team: multirotor,helicopter,fixed_wing,multirotor
  rows: 10
  cols: 10
  cell_size: 100
  sensor_radius: 60
  decision_seconds: 10
  max_decisions: 60
  start_jitter: 10
algorithm:
  type: vdn
  gamma: 0.95
  total_steps: 30000
  learning_starts: 500
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.4
  loss: huber
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_fraction: 1, final_learning_rate: 0.00002}
replay: {capacity: 30000}
evaluation: {episodes: 10, every: 10000}

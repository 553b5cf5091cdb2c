# configs/uav_team6x6.yaml's team, learner and budget on egocentric maps: each vehicle sees
# 5 planes of 12 x 12 pixels, 50 m each, centred on it (the ages it believes, the team-mates it
# hears, the base, outside the area, its energy), through two conv layers; the shared utility
# network takes the agent's id as 4 more planes.
experiment: {name: uav_team6x6_cnn, seed: 0}
environment:
  type: uav_team
  vehicles: vehicles.yaml
  team: multirotor,helicopter,fixed_wing,multirotor
  rows: 6
  cols: 6
  cell_size: 100
  sensor_radius: 60
  decision_seconds: 10
  max_decisions: 60
  start_jitter: 10
  observation: map
  map_height: 12
  map_width: 12
  map_radius: 300
  map_channels: ages,teammates,base,outside,energy
algorithm:
  type: vdn
  gamma: 0.95
  total_steps: 40000
  learning_starts: 500
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.375
  loss: huber
network:
  layers:
    - {conv: 16, kernel: 3, activation: relu}
    - {maxpool: 2}
    - {conv: 16, kernel: 3, activation: relu}
    - {dense: 64, activation: relu}
optimizer: {type: adam, learning_rate: 0.0005, decay_fraction: 1, final_learning_rate: 0.00002}
replay: {capacity: 20000}
evaluation: {episodes: 20, every: 4000}

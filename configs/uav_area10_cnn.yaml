# configs/uav_area10.yaml's mission and budget learned by VDN on egocentric maps through the
# convolutional network of configs/uav_team6x6_cnn.yaml. The 12 x 12 pixels reach 500 m around
# each vehicle (83 m per pixel for 100 m cells), so a vehicle at the centre sees the whole
# 1 km area at the cost per observation of the 6 x 6 runs. configs/sweeps/uav_area10_cnn.yaml
# sets the team to 2, 4 and 8 vehicles.
experiment: {name: uav_area10_cnn, seed: 0}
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
  observation: map
  map_height: 12
  map_width: 12
  map_radius: 500
  map_channels: ages,teammates,base,outside,energy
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
  layers:
    - {conv: 16, kernel: 3, activation: relu}
    - {maxpool: 2}
    - {conv: 16, kernel: 3, activation: relu}
    - {dense: 64, activation: relu}
optimizer: {type: adam, learning_rate: 0.0005, decay_fraction: 1, final_learning_rate: 0.00002}
replay: {capacity: 30000}
evaluation: {episodes: 10, every: 10000}

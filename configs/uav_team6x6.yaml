# A mixed team of four on persistent surveillance of a 6 x 6 area of 100 m cells, learned by VDN
# on feature vectors (own state, the team-mates heard, the believed ages of the 3 x 3 cells
# around). configs/uav_team6x6_cnn.yaml is the same learner and budget on egocentric maps
# through a convolutional network; configs/sweeps/uav_team6x6.yaml runs both over three seeds
# with the scripted patrol and the random policy on the same episodes.
experiment: {name: uav_team6x6, seed: 0}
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
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_fraction: 1, final_learning_rate: 0.00002}
replay: {capacity: 40000}
evaluation: {episodes: 20, every: 4000}

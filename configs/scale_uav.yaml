# Team size against cost for the UAV team (the mission of configs/uav_team4.yaml on a 4 x 4
# area): the scale sweeps (configs/sweeps/scale_*.yaml) set environment.team to 2, 4 and 8
# vehicles of mixed types and algorithm.type to each learner; a short budget and a single
# evaluation at the end, so the wall time is the learner's and the simulator's.
experiment: {name: scale_uav, seed: 0}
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
  type: vdn
  gamma: 0.95
  total_steps: 10000
  learning_starts: 500
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.5
  loss: huber
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
replay: {capacity: 10000}
evaluation: {episodes: 10, every: 10000}

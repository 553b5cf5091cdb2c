# VDN of configs/uav_area10.yaml with recurrent agents under limited communication: no links
# (comm_range 0), so each vehicle knows only what it saw itself, and the gru in its utility
# network is its memory of the episode. configs/sweeps/uav_area10_vdn_gru.yaml runs it against
# the same VDN without the gru (configs/sweeps/uav_area10_vdn_comm.yaml).
experiment: {name: uav_area10_vdn_gru, seed: 0}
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
  communication: range
  comm_range: 0
  comm_penalty: 0
algorithm:
  type: vdn
  gamma: 0.95
  total_steps: 30000
  learning_starts: 500
  batch_size: 8
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.4
  # Chunks of 20 decisions after 10 of burn-in, 8 of them per update every second step.
  sequence_length: 20
  burn_in: 10
  train_frequency: 2
  loss: huber
network:
  layers: [{dense: 64, activation: relu}, {gru: 64}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 29500, final_learning_rate: 0.00002}
replay: {capacity: 30000}
evaluation: {episodes: 10, every: 10000}

# A mixed team of four (two multi-rotors, a helicopter and a fixed-wing) on persistent
# surveillance of a 4 x 4 area of 100 m cells in the ODE world, learned by VDN with
# decentralized execution: each vehicle acts on its own observation (own state, the others in
# communication range, the ages of the cells around it) through one shared utility network of
# 6 outputs; a joint-action DQN would need 6^4 = 1,296. Baseline on the same episodes:
# configs/uav_team4_patrol.yaml.
experiment: {name: uav_team4, seed: 0}
environment:
  type: uav_team
  vehicles: vehicles.yaml
  team: multirotor,helicopter,fixed_wing,multirotor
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

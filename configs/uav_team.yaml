# Centralized DQN for a team of two (a multi-rotor and a helicopter) on persistent surveillance
# of a 3 x 3 area of 100 m cells in the ODE world: 36 joint actions (loiter, four neighbours,
# return to base, per vehicle), one decision per 10 s of flight, 40 decisions per episode.
# Baselines on the same episodes: configs/uav_team_patrol.yaml (scripted patrol, and with
# algorithm.policy=random the random policy).
experiment: {name: uav_team, seed: 0}
environment:
  type: uav_team
  vehicles: vehicles.yaml
  team: multirotor,helicopter
  rows: 3
  cols: 3
  cell_size: 100
  sensor_radius: 60
  decision_seconds: 10
  max_decisions: 40
  start_jitter: 10
algorithm:
  type: dqn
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

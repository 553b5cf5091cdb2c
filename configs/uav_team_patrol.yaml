# The scripted patrol on the UAV team mission of configs/uav_team.yaml (a baseline for DQN):
# each vehicle follows a boustrophedon route over the cells from its own offset and refuels
# below 30% energy. `algorithm.policy=random` gives the random baseline.
experiment: {name: uav_team_patrol, seed: 0}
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
algorithm: {type: baseline, policy: heuristic, gamma: 0.95}
evaluation: {episodes: 20}

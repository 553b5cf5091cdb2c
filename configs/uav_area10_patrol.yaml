# The scripted patrol (algorithm.policy=random: the random policy) for the mission of
# configs/uav_area10.yaml, on the same seeds and episodes.
experiment: {name: uav_area10_patrol, seed: 0}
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
algorithm: {type: baseline, policy: heuristic, gamma: 0.95}
evaluation: {episodes: 10}

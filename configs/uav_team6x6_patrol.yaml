# The scripted patrol (and with algorithm.policy=random the random policy) for the mixed team
# of four over 6 x 6 cells of configs/uav_team6x6.yaml, on the same seeds and episodes.
experiment: {name: uav_team6x6_patrol, seed: 0}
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
algorithm: {type: baseline, policy: heuristic, gamma: 0.95}
evaluation: {episodes: 20}

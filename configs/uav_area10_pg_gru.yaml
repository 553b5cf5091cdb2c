# The actor-critic of configs/uav_area10_pg.yaml with a gru actor under limited communication:
# no links (comm_range 0), so each vehicle knows only what it saw itself and where it has been,
# and its memory of the episode is all it has of the others. Each copy's rollout is replayed in
# chunks from the actor's state (README, "Recurrent agents"). configs/sweeps/uav_area10_pg_gru.yaml
# runs it at links of 0 and 200 m against the same actor without the gru
# (configs/sweeps/uav_area10_pg_comm.yaml).
experiment: {name: uav_area10_pg_gru, seed: 0}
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
  type: policy_gradient
  gamma: 0.95
  total_steps: 30000
  rollout_steps: 256
  gae_lambda: 0.95
  clip: 0.1
  entropy_coef: 0.01
network:
  layers: [{dense: 64, activation: relu}, {gru: 64}]
optimizer: {type: adam, learning_rate: 0.0005}
evaluation: {episodes: 10, every: 10000}

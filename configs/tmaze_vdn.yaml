# The T-maze of configs/tmaze_drqn.yaml for the team learners with recurrent agents (a team of
# one here): VDN whose shared utility network holds a gru, trained on whole episodes (chunks of
# 16 steps); iql and qmix take the same keys. Without the gru its greedy policy guesses.
experiment: {name: tmaze_vdn, seed: 0}
environment: {type: tmaze, length: 10}
algorithm:
  type: vdn
  gamma: 0.95
  total_steps: 12000
  learning_starts: 1000
  batch_size: 16
  sequence_length: 16
  epsilon_start: 1.0
  epsilon_end: 0.05
  epsilon_decay_fraction: 0.5
  target_update: 500
network:
  layers: [{dense: 32, activation: relu}, {gru: 32}]
optimizer: {learning_rate: 0.001}
replay: {capacity: 12000}
evaluation: {every: 2000, episodes: 50}

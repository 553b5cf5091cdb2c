# Bakker's T-maze with a corridor of 10 cells: the cue seen at the start names the arm that pays
# at the junction, 11 steps later. A gru carries it (drqn, whole episodes replayed: the chunks
# of 16 steps are longer than any episode the greedy policy runs); dqn on a stack of the last 8
# observations cannot see it and guesses (configs/tmaze_stack.yaml). Greedy return 1 is optimal.
experiment: {name: tmaze_drqn, seed: 0}
environment: {type: tmaze, length: 10}
algorithm:
  type: drqn
  input: observations
  gamma: 0.95
  total_steps: 12000
  learning_starts: 1000
  batch_size: 16
  sequence_length: 16
  burn_in: 0
  epsilon_start: 1.0
  epsilon_end: 0.05
  epsilon_decay_fraction: 0.5
  target_update: 500
network:
  layers: [{dense: 32, activation: relu}, {gru: 32}]
optimizer: {learning_rate: 0.001}
replay: {capacity: 12000}
evaluation: {every: 2000, episodes: 50}

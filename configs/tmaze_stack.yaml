# The T-maze of configs/tmaze_drqn.yaml learned by dqn on a stack of the last 8 observations
# (observation.history): the cue is 11 steps back at the junction, out of the stack's reach, so
# the greedy policy guesses the arm (return about 0). A stack of 11 frames sees it.
experiment: {name: tmaze_stack, seed: 0}
environment: {type: tmaze, length: 10}
observation: {history: 8}
algorithm:
  type: dqn
  input: observations
  gamma: 0.95
  total_steps: 12000
  learning_starts: 1000
  batch_size: 32
  epsilon_start: 1.0
  epsilon_end: 0.05
  epsilon_decay_fraction: 0.5
  target_update: 500
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {learning_rate: 0.001}
replay: {capacity: 12000}
evaluation: {every: 2000, episodes: 50}

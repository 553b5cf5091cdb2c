# DQN with prioritized replay on Gymnasium's CartPole-v1: 4-64-64-2 relu, batch 32, capacity
# 10,000, Adam, one update per environment step. steps_to_convergence is the step from which
# the greedy return (10 episodes) stays at 475 or more to the end.
experiment: {name: cartpole_dqn, seed: 0}
environment: {type: cartpole}
algorithm:
  type: dqn
  gamma: 0.99
  total_steps: 100000
  learning_starts: 1000
  batch_size: 32
  train_frequency: 1
  target_update: 500
  double_dqn: true
  epsilon_decay_fraction: 0.2
  loss: huber
  reference: value
  reference_value: 500
  tolerance: 25
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
replay: {capacity: 10000, prioritized: true}
evaluation: {episodes: 10, every: 2000}

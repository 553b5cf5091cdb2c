# Centralized DQN on persistent search and track with two UAVs (one output per joint action,
# 3^2 = 9): the exact value of its greedy policy from the start is judged against the optimum
# V*(start) = 61.2288 of value iteration on the compiled model (configs/pst2.yaml). Three UAVs:
#   marl-run configs/pst_dqn.yaml environment.agents=3      (V* = 91.0183, factored)
experiment: {name: pst_dqn, seed: 0}
environment: {type: pst, agents: 2}
algorithm:
  type: dqn
  gamma: 0.9
  total_steps: 300000
  learning_starts: 1000
  batch_size: 64
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.333333
  epsilon_end: 0.05
  relative_tolerance: 0.05
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 300000, final_learning_rate: 0.00002}
replay: {capacity: 50000}
evaluation: {episodes: 20, every: 20000}

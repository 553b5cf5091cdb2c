# Centralized DQN on persistent search and track with three UAVs (27 joint actions): the exact
# value of its greedy policy from the start is judged against V*(start) = 91.0183 of factored
# value iteration (configs/pst3.yaml). configs/pst_dqn.yaml with a network twice as wide (two
# layers of 128 units; with 64 the greedy policy plateaued at about 90% of V*) and 500,000 steps
# (at 300,000 it was within 5% of V* on 3 seeds of 5, just short on the other two).
experiment: {name: pst3_dqn, seed: 0}
environment: {type: pst, agents: 3}
algorithm:
  type: dqn
  gamma: 0.9
  total_steps: 500000
  learning_starts: 1000
  batch_size: 64
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.2
  epsilon_end: 0.05
  relative_tolerance: 0.05
network:
  layers: [{dense: 128, activation: relu}, {dense: 128, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 500000, final_learning_rate: 0.00002}
replay: {capacity: 50000}
evaluation: {episodes: 20, every: 20000}

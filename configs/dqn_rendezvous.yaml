# DQN on 2-agent 5x5 Rendezvous, centralized over the 25 joint actions, from the agents'
# (row, col) positions, with a network of 12% of the tabular parameter count (1,577 of
# 529 x 25 = 13,225). Converged when the exact discounted value of the greedy policy from the
# start is within 0.02 of the value-iteration optimum V*(start) = 0.3277 (6% of it; a quarter of
# one step's team cost of 0.08) at every evaluation to the end. The short setting of the report's
# Figures 13-14, used by the tests, the convergence regression and the replay figures 16-17.
experiment: {name: dqn_rendezvous, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 40000
  learning_starts: 1000
  batch_size: 32
  epochs: 1
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.25
  tolerance: 0.02
network:
  layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]
# The rate falls to 2e-5 over the run, so the greedy policy settles instead of flipping between
# nearly tied joint actions.
optimizer: {type: adam, learning_rate: 0.001, decay_steps: 40000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

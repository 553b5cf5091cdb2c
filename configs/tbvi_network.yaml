# Trajectory-based value iteration with a network (report section 4.7 with 4.9-4.11): Q(s, .)
# from a small relu network on the scaled (row, col) of the 4x3 grid world.
experiment: {name: tbvi_network, seed: 0}
environment:
  type: gridworld
  map: maps/4x3.txt
algorithm:
  type: tbvi
  gamma: 0.95
  representation: network
  epochs: 5
  max_trajectories: 6000
network:
  layers: [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
# At 0.001 and 6,000 trajectories seeds 0-7 all reach the optimum (policy value 0.501); at 0.003
# and 3,000 half of them stop short (down to -0.8).
optimizer: {type: adam, learning_rate: 0.001}
evaluation: {episodes: 1000, every: 100}

# The team learners on persistent search and track with two UAVs, decentralized execution: each
# UAV acts on its own observation only (its location, fuel, actuator and sensor, and whether some
# UAV covers comms), through a shared utility network with a one-hot agent id. VDN here; the same
# config runs the others and three UAVs:
#   marl-run configs/pst_team.yaml algorithm.type=qmix
#   marl-run configs/pst_team.yaml algorithm.type=iql environment.agents=3
# Judged on the exact value of the greedy team policy from the start against the centralized
# optimum V*(start) = 61.2288 (n = 2; 91.0183 for n = 3), within 5%.
experiment: {name: pst_team, seed: 0}
environment: {type: pst, agents: 2}
algorithm:
  type: vdn
  gamma: 0.9
  total_steps: 300000
  learning_starts: 1000
  batch_size: 64
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.333333
  relative_tolerance: 0.05
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 300000, final_learning_rate: 0.00002}
replay: {capacity: 50000}
evaluation: {episodes: 20, every: 20000}

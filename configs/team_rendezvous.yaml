# The team learners on 2-agent 5x5 Rendezvous (the setting of configs/dqn_rendezvous.yaml), with
# decentralized execution: each agent acts on its own observation, its (row, col) and the
# offsets of the others it sees (view_radius 10: all of them; view_radius 1: only neighbours).
# VDN here; the same config runs the others:
#   marl-run configs/team_rendezvous.yaml algorithm.type=iql
#   marl-run configs/team_rendezvous.yaml algorithm.type=qmix environment.view_radius=1
# Converged when the exact value of the greedy team policy from the start is within 0.02 of the
# centralized optimum V*(start) = 0.3277 at every evaluation to the end.
experiment: {name: team_rendezvous, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
  view_radius: 10
algorithm:
  type: vdn
  gamma: 0.95
  total_steps: 40000
  learning_starts: 1000
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.25
  tolerance: 0.02
network:
  layers: [{dense: 32, activation: relu}, {dense: 24, activation: relu}]
optimizer: {type: adam, learning_rate: 0.001, decay_steps: 40000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 200, every: 1000}

# Two agents on the 5x5 Rendezvous map (report Figure 5), solved exactly by value iteration over
# the joint state (23^2 states) and joint action (5^2 actions). The reference for deep methods.
experiment: {name: rendezvous2, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
algorithm: {type: value_iteration, gamma: 0.95}
evaluation: {episodes: 1000}

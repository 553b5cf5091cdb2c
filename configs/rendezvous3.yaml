# Three agents on the 5x5 Rendezvous map with random starts: 23^3 = 12,167 joint states and
# 125 joint actions, still solved exactly by value iteration (a few seconds).
experiment: {name: rendezvous3, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 3
  start: random
algorithm: {type: value_iteration, gamma: 0.95}
evaluation: {episodes: 1000}

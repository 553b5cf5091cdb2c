# 6 agents of 5 moves: 15,625 joint actions, above dqn's limit.
experiment: {name: bad}
environment:
  type: rendezvous
  map: ../../../configs/maps/rendezvous10x10.txt
  agents: 6
algorithm: {type: dqn, total_steps: 10}

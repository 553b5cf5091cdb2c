experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
  slip: [0.1, 0.2]
algorithm:
  type: value_iteration

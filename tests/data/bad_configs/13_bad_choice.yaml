experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
  start: randm
algorithm:
  type: value_iteration

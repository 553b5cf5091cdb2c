experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
pixels:
  width: 16
algorithm:
  type: value_iteration

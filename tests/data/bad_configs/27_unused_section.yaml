experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
algorithm:
  type: value_iteration
network:
  layers: [{dense: 8}]

experiment:
  name: bad
environment:
  type: gridwold
  map: ../../../configs/maps/4x3.txt
algorithm:
  type: value_iteration

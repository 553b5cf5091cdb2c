experiment:
  name: bad
environment:
  map: ../../../configs/maps/4x3.txt
algorithm:
  type: value_iteration

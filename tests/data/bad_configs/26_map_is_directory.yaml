experiment:
  name: bad
environment:
  type: gridworld
  map: ../maps
algorithm:
  type: value_iteration

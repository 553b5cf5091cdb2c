experiment:
  name: bad
environment:
  type: gridworld
  map: ../maps/no_start.txt
algorithm:
  type: value_iteration

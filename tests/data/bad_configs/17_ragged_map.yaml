experiment:
  name: bad
environment:
  type: gridworld
  map: ../maps/ragged.txt
algorithm:
  type: value_iteration

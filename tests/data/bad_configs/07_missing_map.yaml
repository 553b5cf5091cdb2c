experiment:
  name: bad
environment:
  type: gridworld
  map: maps/nope.txt
algorithm:
  type: value_iteration

experiment:
  name: bad
environment:
  type: gridworld
  slip: 0.1
algorithm:
  type: value_iteration

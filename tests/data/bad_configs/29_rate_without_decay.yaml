experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
algorithm:
  type: dqn
optimizer:
  learning_rate: 0.001
  final_learning_rate: 0.0001

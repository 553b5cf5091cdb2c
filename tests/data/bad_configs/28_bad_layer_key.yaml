experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
algorithm:
  type: tbvi
  representation: network
network:
  layers: [{dense: 8, activation: relu}, {dense: 4, activaton: tanh}]

experiment:
  name: bad
environment:
  type: gridworld
  map: ../../../configs/maps/4x3.txt
pixels:
  width: 64
  render_size: 32
algorithm:
  type: dqn

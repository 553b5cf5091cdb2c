# DQN on the 4x3 grid world from pixels: the rendered top-down frame, area-averaged to 16 x 16
# gray, through a small convolutional network. Judged, like configs/dqn_gridworld.yaml, on the
# exact value of the greedy policy against V*(start) = 0.501.
experiment: {name: dqn_gridworld_pixels, seed: 0}
environment:
  type: gridworld
  map: maps/4x3.txt
pixels: {width: 16, height: 16, channels: gray, render_size: 64}
algorithm:
  type: dqn
  gamma: 0.95
  total_steps: 30000
  learning_starts: 500
  batch_size: 32
  double_dqn: true
  tau: 0.01
  epsilon_decay_fraction: 0.16667
  tolerance: 0.01
network:
  layers:
    - {conv: 8, kernel: 3, activation: relu}
    - {maxpool: 2}
    - {dense: 32, activation: relu}
optimizer: {type: adam, learning_rate: 0.0005, decay_steps: 30000, final_learning_rate: 0.00002}
replay: {capacity: 10000}
evaluation: {episodes: 50, every: 1000}

# Resolved by marl-run 0.1.0 (4fd1c28ecdfc-dirty); run it again with: marl-run <this file>
experiment:
  name: quickstart
  seed: 2
  memory_limit: 0
environment:
  type: gridworld
  map: /work/main/configs/maps/4x3.txt
  slip: 0.2
  step_reward: -0.04
  goal_reward: 1
  pit_reward: -1
  start: map
  max_steps: 100
algorithm:
  type: value_iteration
  gamma: 0.99
  eta: 1e-06
  max_iterations: 1000
evaluation:
  episodes: 200
  every: 1
  video: false
  video_episodes: 1
  frame_size: 480

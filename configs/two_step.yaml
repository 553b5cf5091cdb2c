# The two-step cooperative game of QMIX (Rashid et al. 2018, section 6.1): agent 0's first action
# picks stage 2A (7 whatever the team does) or 2B (8 for (a1, a1), else at most 1). Uniform
# exploration throughout, as in the paper. QMIX here; VDN and IQL (algorithm.type=vdn, iql)
# cannot represent 2B's payoff additively and choose 2A. The optimum is 0.99 x 8 = 7.92.
experiment: {name: two_step, seed: 0}
environment: {type: matrix_game, game: games/two_step.yaml}
algorithm:
  type: qmix
  gamma: 0.99
  total_steps: 5000
  learning_starts: 100
  batch_size: 32
  target_update: 200
  epsilon_start: 1.0
  epsilon_end: 1.0
network:
  layers: [{dense: 32, activation: relu}]
optimizer: {type: adam, learning_rate: 0.001}
replay: {capacity: 500}
evaluation: {episodes: 1, every: 500}

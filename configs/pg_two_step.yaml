# The factorized actor-critic on the two-step game of QMIX (configs/two_step.yaml): a policy
# search with a state-value baseline, so stage 2B's payoff need not be representable additively.
experiment: {name: pg_two_step, seed: 0}
environment: {type: matrix_game, game: games/two_step.yaml}
algorithm:
  type: policy_gradient
  gamma: 0.99
  total_steps: 20000
  rollout_steps: 64
  entropy_coef: 0.01
network:
  layers: [{dense: 32, activation: tanh}]
optimizer: {type: adam, learning_rate: 0.001}
evaluation: {episodes: 1, every: 1000}

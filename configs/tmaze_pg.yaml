# The T-maze of configs/tmaze_drqn.yaml learned by the actor-critic (PPO) with a gru actor: each
# environment copy's rollout is replayed as one sequence from the actor's state at the rollout's
# start, so the gru learns to carry the cue; the critic reads the global state (Markov) and has
# no gru. The same actor without the gru (network.layers without it) can only guess.
experiment: {name: tmaze_pg, seed: 0}
environment: {type: tmaze, length: 10}
algorithm:
  type: policy_gradient
  gamma: 0.95
  total_steps: 40000
  rollout_steps: 64
  envs: 4
  minibatches: 2
  epochs: 4
  entropy_coef: 0.05
  entropy_coef_end: 0.0
  entropy_decay_steps: 30000
network:
  layers: [{dense: 32, activation: relu}, {gru: 32}]
optimizer: {learning_rate: 0.001}
evaluation: {every: 4000, episodes: 50}

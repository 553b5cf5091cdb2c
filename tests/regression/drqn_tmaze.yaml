# Deep recurrent Q-learning on the T-maze (configs/tmaze_drqn.yaml): the gru's greedy policy
# earns the optimum, 1, remembering the cue for 11 steps.
name: drqn_tmaze
config: ../../configs/tmaze_drqn.yaml
overrides: [algorithm.total_steps=8000, evaluation.every=2000]
seeds: [0, 1]
final: {key: eval_return_mean, band: 0.001}

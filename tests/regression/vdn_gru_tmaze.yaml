# VDN with recurrent agents on the T-maze (configs/tmaze_vdn.yaml): the gru utilities' greedy
# policy earns the optimum, 1.
name: vdn_gru_tmaze
config: ../../configs/tmaze_vdn.yaml
overrides: [algorithm.total_steps=8000, evaluation.every=2000]
seeds: [0, 1]
final: {key: eval_return_mean, band: 0.001}

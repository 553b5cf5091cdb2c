# The actor-critic with a gru actor on the T-maze (configs/tmaze_pg.yaml): its greedy policy
# earns the optimum, 1, remembering the cue for 11 steps.
name: pg_gru_tmaze
config: ../../configs/tmaze_pg.yaml
overrides: []
seeds: [0, 1]
final: {key: eval_return_mean, band: 0.001}

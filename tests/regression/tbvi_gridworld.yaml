# Tabular TBVI on the 4x3 world (Figure 9's setting), three seeds.
name: tbvi_gridworld
config: ../../configs/figure9.yaml
overrides: [evaluation.episodes=100, evaluation.every=20]
seeds: [0, 1, 2]
convergence: {key: trajectories, max_ratio: 1.25}
final: {key: eval_return_mean, band: 0.03}

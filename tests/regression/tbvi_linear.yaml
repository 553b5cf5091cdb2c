# TBVI with a linear representation (one-hot state features) and step size 0.5 on the 4x3
# world: a learning rate that matters (the broken-setting test sets it near 0).
name: tbvi_linear
config: ../../configs/figure9.yaml
overrides: [algorithm.representation=linear, algorithm.features=state, algorithm.alpha=0.5,
            algorithm.max_trajectories=5000, evaluation.episodes=100, evaluation.every=50]
seeds: [0, 1, 2]
convergence: {key: trajectories, max_ratio: 1.25}
final: {key: eval_return_mean, band: 0.03}

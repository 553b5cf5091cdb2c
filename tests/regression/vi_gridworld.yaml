# Value iteration on the 4x3 world (the quickstart), three seeds.
name: vi_gridworld
config: ../../configs/quickstart.yaml
overrides: [evaluation.episodes=100]
seeds: [0, 1, 2]
convergence: {key: iterations, max_ratio: 1.25}
final: {key: eval_return_mean, band: 0.03}

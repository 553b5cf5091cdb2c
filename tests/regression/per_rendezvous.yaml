# The same with prioritized replay (configs/figure16.yaml, alpha 0.6), three seeds.
name: per_rendezvous
config: ../../configs/figure16.yaml
overrides: [evaluation.episodes=20]
seeds: [0, 1, 2]
convergence: {key: steps_to_convergence, max_ratio: 1.25}
final: {key: policy_value, band: 0.01}

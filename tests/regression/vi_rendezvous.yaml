# Value iteration on 2-agent Rendezvous 5x5, two seeds.
name: vi_rendezvous
config: ../../configs/rendezvous2.yaml
overrides: [evaluation.episodes=200]
seeds: [0, 1]
convergence: {key: iterations, max_ratio: 1.25}
final: {key: eval_return_mean, band: 0.03}

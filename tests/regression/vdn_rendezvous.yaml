# VDN with decentralized execution on 2-agent Rendezvous (configs/team_rendezvous.yaml).
name: vdn_rendezvous
config: ../../configs/team_rendezvous.yaml
overrides: [evaluation.episodes=20]
seeds: [0, 1, 2]
convergence: {key: steps_to_convergence, max_ratio: 1.25}
final: {key: policy_value, band: 0.01}

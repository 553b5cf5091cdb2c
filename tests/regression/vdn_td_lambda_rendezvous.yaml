# VDN on lambda-returns (td_lambda 0.5) of feed-forward utilities, chunks of 8 steps, on 2-agent
# Rendezvous (configs/team_rendezvous.yaml): the chunk learner without recurrent state.
name: vdn_td_lambda_rendezvous
config: ../../configs/team_rendezvous.yaml
overrides: [algorithm.td_lambda=0.5, algorithm.sequence_length=8, algorithm.batch_size=4,
            evaluation.episodes=20]
seeds: [0, 1, 2]
convergence: {key: steps_to_convergence, max_ratio: 1.25}
final: {key: policy_value, band: 0.01}

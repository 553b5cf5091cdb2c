# DQN on the 4x3 world (configs/dqn_gridworld.yaml), three seeds; judged on the exact value of
# the greedy policy.
name: dqn_gridworld
config: ../../configs/dqn_gridworld.yaml
overrides: [evaluation.episodes=20]
seeds: [0, 1, 2]
convergence: {key: steps_to_convergence, max_ratio: 1.25}
final: {key: policy_value, band: 0.01}

# Centralized DQN for the two-vehicle team (configs/uav_team.yaml), shortened to 16k decisions:
# its mean over four seeds must stay within 10 of the golden mean, which beats the scripted
# patrol (-96.3). One seed alone moves by 15 and more between builds for different processors
# (the network's last bits differ, docs/design.md "Builds and determinism"; seeds range from -64
# to -121 on either), the mean of four by about 6.
name: uav_dqn
config: ../../configs/uav_team.yaml
overrides: [algorithm.total_steps=16000, replay.capacity=16000, evaluation.every=4000,
            evaluation.episodes=5]
seeds: [0, 1, 2, 3]
final: {key: eval_return_mean, band: 10}

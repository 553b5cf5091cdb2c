# Centralized DQN for the two-vehicle team (configs/uav_team.yaml), shortened to 16k decisions:
# it must stay within 5 of its golden return, which beats the scripted patrol (-96.3).
name: uav_dqn
config: ../../configs/uav_team.yaml
overrides: [algorithm.total_steps=16000, optimizer.decay_steps=15500,
            algorithm.epsilon_decay_steps=6000, replay.capacity=16000, evaluation.every=4000,
            evaluation.episodes=5]
seeds: [0]
final: {key: eval_return_mean, band: 5}

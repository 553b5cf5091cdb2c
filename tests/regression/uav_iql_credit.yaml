# Independent Q-learners, each vehicle on its own credit (configs/sweeps/uav_area10_credit.yaml),
# four vehicles over 10 x 10 cells, shortened to 16k decisions: the mean of two seeds must stay
# within 30 of the golden mean, which beats the scripted patrol's -764.4 (docs/results.md).
name: uav_iql_credit
config: ../../configs/uav_area10.yaml
overrides: [algorithm.type=iql, algorithm.credit=true, algorithm.reward=own,
            algorithm.total_steps=16000,
            algorithm.epsilon_decay_fraction=0.375, replay.capacity=16000, evaluation.every=4000,
            evaluation.episodes=5]
seeds: [0, 1]
final: {key: eval_return_mean, band: 30}

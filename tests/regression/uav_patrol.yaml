# The scripted patrol on the UAV team mission (configs/uav_team_patrol.yaml): the physics,
# controllers and surveillance rules behind its return must not drift.
name: uav_patrol
config: ../../configs/uav_team_patrol.yaml
overrides: [evaluation.episodes=5]
seeds: [0]
final: {key: eval_return_mean, band: 1.0}

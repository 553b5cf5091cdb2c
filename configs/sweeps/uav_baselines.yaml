# The scripted patrol and the random policy on the UAV team mission, on the seeds of
# configs/sweeps/uav_team.yaml (each seed's evaluation episodes are the same for all three).
name: uav_baselines
base: ../uav_team_patrol.yaml
grid:
  algorithm.policy: [heuristic, random]
seeds: 3
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

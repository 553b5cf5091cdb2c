# The scripted patrol and the random policy for the mixed team of four, on the seeds of
# configs/sweeps/uav_team4.yaml (each seed's evaluation episodes are the same for all).
name: uav_team4_baselines
base: ../uav_team4_patrol.yaml
grid:
  algorithm.policy: [heuristic, random]
seeds: 3
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

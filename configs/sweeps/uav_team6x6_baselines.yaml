# The scripted patrol and the random policy for the team of uav_team6x6, on the same seeds.
name: uav_team6x6_baselines
base: ../uav_team6x6_patrol.yaml
grid:
  algorithm.policy: [heuristic, random]
seeds: 3
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

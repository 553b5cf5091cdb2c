# The scripted patrol and the random policy on the 10 x 10 mission, on the seeds of uav_area10.
name: uav_area10_baselines
base: ../uav_area10_patrol.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor", "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.policy: [heuristic, random]
seeds: 3
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

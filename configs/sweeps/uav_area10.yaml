# VDN on the 10 x 10 mission with 2, 4 and 8 vehicles of mixed types, three seeds; the
# joint-action DQN in uav_area10_dqn, the baselines in uav_area10_baselines.
name: uav_area10
base: ../uav_area10.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor", "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.type: [vdn]
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

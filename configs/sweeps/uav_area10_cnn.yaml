# VDN on maps through a CNN (configs/uav_area10_cnn.yaml) with 2, 4 and 8 vehicles over the
# 10 x 10 area, on the seeds and budget of uav_area10.
name: uav_area10_cnn
base: ../uav_area10_cnn.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor", "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.type: [vdn]
seeds: 3
slurm: {time: "00:40:00", cpus_per_task: 1, mem: 4G}

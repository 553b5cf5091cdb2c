# VDN on egocentric maps through a convolutional network (configs/uav_team6x6_cnn.yaml), on the
# seeds and budget of uav_team6x6.
name: uav_team6x6_cnn
base: ../uav_team6x6_cnn.yaml
grid:
  algorithm.type: [vdn]
seeds: 3
slurm: {time: "00:30:00", cpus_per_task: 1, mem: 2G}

# VDN on the mixed team of four over 6 x 6 cells, on feature vectors, three seeds; the same on
# egocentric maps through a CNN in uav_team6x6_cnn, the baselines in uav_team6x6_baselines.
name: uav_team6x6
base: ../uav_team6x6.yaml
grid:
  algorithm.type: [vdn]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

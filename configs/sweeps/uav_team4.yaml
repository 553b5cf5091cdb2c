# VDN on the mixed team of four (configs/uav_team4.yaml), three seeds; the scripted patrol and
# the random policy on the same seeds in uav_team4_baselines.
name: uav_team4
base: ../uav_team4.yaml
grid:
  algorithm.type: [vdn, iql]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

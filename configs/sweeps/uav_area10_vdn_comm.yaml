# VDN of configs/uav_area10.yaml (no gru) under the limited communication of
# configs/uav_area10_vdn_gru.yaml: no links, no penalty; three seeds.
name: uav_area10_vdn_comm
base: ../uav_area10.yaml
grid:
  environment.communication: [range]
  environment.comm_penalty: [0]
  environment.comm_range: [0]
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

# VDN with recurrent agents on the 10 x 10 mission without links (configs/uav_area10_vdn_gru.yaml);
# three seeds.
name: uav_area10_vdn_gru
base: ../uav_area10_vdn_gru.yaml
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

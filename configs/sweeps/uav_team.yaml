# Centralized DQN for the UAV team (configs/uav_team.yaml), three seeds.
name: uav_team
base: ../uav_team.yaml
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

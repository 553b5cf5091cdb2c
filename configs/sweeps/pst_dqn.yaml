# Centralized DQN on persistent search and track, two and three UAVs, five seeds.
name: pst_dqn
base: ../pst_dqn.yaml
grid:
  environment.agents: [2, 3]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

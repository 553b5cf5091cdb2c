# Value iteration on the 4x3 world over discount factors and slip, three seeds each.
name: gamma
base: ../quickstart.yaml
grid:
  algorithm.gamma: [0.8, 0.95, 0.99]
groups:
  - {environment.slip: [0.1, 0.2]}
seeds: 3
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

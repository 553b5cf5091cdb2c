# The factorized actor-critic on persistent search and track, both executions, two and three
# UAVs, five seeds.
name: pst_pg
base: ../pst_pg.yaml
grid:
  algorithm.execution: [decentralized, centralized]
  environment.agents: [2, 3]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

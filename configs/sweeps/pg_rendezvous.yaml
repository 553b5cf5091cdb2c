# The factorized actor-critic on 2-agent Rendezvous: decentralized (MAPPO) and centralized
# execution, fully observed and with view_radius 1, five seeds.
name: pg_rendezvous
base: ../pg_rendezvous.yaml
grid:
  algorithm.execution: [decentralized, centralized]
  environment.view_radius: [10, 1]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

# The factorized actor-critic in the Rendezvous scale table, n = 2, 4, 8, five seeds.
name: scale_rendezvous_pg
base: ../scale_rendezvous_pg.yaml
grid:
  environment.agents: [2, 4, 8]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

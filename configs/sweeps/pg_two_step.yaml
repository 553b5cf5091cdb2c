# The factorized actor-critic on the two-step game, both executions, five seeds.
name: pg_two_step
base: ../pg_two_step.yaml
grid:
  algorithm.execution: [decentralized, centralized]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

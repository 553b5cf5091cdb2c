# The two-step game of QMIX, five seeds of each team learner.
name: two_step
base: ../two_step.yaml
grid:
  algorithm.type: [iql, vdn, qmix]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

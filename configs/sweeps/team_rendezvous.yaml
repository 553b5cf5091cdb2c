# The team learners on 2-agent Rendezvous, fully observed and with view_radius 1, five seeds.
name: team_rendezvous
base: ../team_rendezvous.yaml
grid:
  algorithm.type: [iql, vdn, qmix]
  environment.view_radius: [10, 1]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

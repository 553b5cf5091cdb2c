# The team learners (decentralized execution) on persistent search and track, two and three
# UAVs, five seeds.
name: pst_team
base: ../pst_team.yaml
grid:
  algorithm.type: [iql, vdn, qmix]
  environment.agents: [2, 3]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

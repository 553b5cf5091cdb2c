# The team learners (decentralized execution) on persistent search and track, two and three
# UAVs, five seeds. With three UAVs an update comes every second step (train_frequency 2), which
# halves the cost of the three agents' updates.
name: pst_team
base: ../pst_team.yaml
grid:
  algorithm.type: [iql, vdn, qmix]
groups:
  - {environment.agents: [2, 3], algorithm.train_frequency: [1, 2]}
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

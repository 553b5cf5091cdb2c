# Team size against cost on 10x10 Rendezvous: iql, vdn and qmix at n = 2, 4, 8, five seeds
# (scale_rendezvous_pg and scale_rendezvous_dqn hold the other learners).
name: scale_rendezvous
base: ../scale_rendezvous.yaml
grid:
  environment.agents: [2, 4, 8]
  algorithm.type: [iql, vdn, qmix]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}

# Rendezvous on the 10 x 10 map with four agents (configs/scale_rendezvous_pg.yaml), ten times its
# budget (300,000 steps): the decentralized actor-critic with a dense actor and with a gru
# actor; three seeds.
name: rendezvous4_pg
base: ../scale_rendezvous_pg.yaml
grid:
  environment.agents: [4]
  algorithm.total_steps: [300000]
  network.layers:
    - [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
    - [{dense: 64, activation: relu}, {gru: 64}]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

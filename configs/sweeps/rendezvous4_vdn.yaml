# Rendezvous on the 10 x 10 map with four agents (configs/scale_rendezvous.yaml), ten times its
# budget (300,000 steps): VDN with one- and three-step returns, exploration annealed over a
# tenth of the steps or nine tenths; three seeds. Reported as meetings per evaluation episode
# and return (docs/results.md).
name: rendezvous4_vdn
base: ../scale_rendezvous.yaml
grid:
  environment.agents: [4]
  algorithm.total_steps: [300000]
  replay.capacity: [100000]
  algorithm.n_step: [1, 3]
  algorithm.epsilon_decay_fraction: [0.1, 0.9]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

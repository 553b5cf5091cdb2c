# The centralized actor-critic on PST with three UAVs, with what closed most of its gap to V* in
# trials: 1,000,000 steps with the entropy bonus annealed from 0.5 to 0 over the first 800,000,
# GAE's lambda at 0.8 (0.95 carried the errors of a critic still learning further), PopArt on the
# critic and 8 epochs per rollout; with the learning rate constant, and falling to a tenth over
# the run. Five seeds each.
name: pst3_pg_long
base: ../pst_pg.yaml
set:
  environment.agents: 3
  algorithm.execution: centralized
  algorithm.total_steps: 1000000
  algorithm.entropy_coef: 0.5
  algorithm.entropy_coef_end: 0.0
  algorithm.entropy_decay_steps: 800000
  algorithm.gae_lambda: 0.8
  algorithm.value_normalization: true
  algorithm.epochs: 8
groups:
  - {optimizer.decay_fraction: [0, 1], optimizer.final_learning_rate: [0, 0.00005]}
seeds: 5
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

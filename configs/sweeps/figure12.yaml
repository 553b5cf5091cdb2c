# Report Figure 12: batch size / memory size / epochs, five seeds each; the report's four rows,
# then the setting of configs/dqn_rendezvous.yaml (memory 10,000, one pass) for contrast.
#   scripts/sweep.py configs/sweeps/figure12.yaml
#   scripts/plot.py results/sweeps/figure12 --x step --y policy_value \
#       --group-by algorithm.batch_size,replay.capacity,algorithm.epochs --out results/figure12
name: figure12
base: ../figure12.yaml
groups:
  - algorithm.batch_size: [1, 32, 32, 128, 32]
    replay.capacity: [1, 128, 128, 256, 10000]
    algorithm.epochs: [10, 10, 25, 10, 1]
    optimizer.decay_steps: [500000, 500000, 1250000, 500000, 50000]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

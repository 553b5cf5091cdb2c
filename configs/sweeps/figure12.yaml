# Report Figure 12: batch size / memory size / epochs, five seeds each.
#   scripts/sweep.py configs/sweeps/figure12.yaml
#   scripts/plot.py results/sweeps/figure12 --x step --y policy_value \
#       --group-by algorithm.batch_size,replay.capacity,algorithm.epochs --out results/figure12
name: figure12
base: ../figure12.yaml
groups:
  - algorithm.batch_size: [1, 32, 32, 128]
    replay.capacity: [1, 128, 128, 256]
    algorithm.epochs: [10, 10, 25, 10]
    optimizer.decay_steps: [500000, 500000, 1250000, 500000]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

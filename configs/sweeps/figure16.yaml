# Report Figure 16: the prioritization exponent alpha (0 samples uniformly), ten seeds each.
name: figure16
base: ../figure16.yaml
grid:
  replay.alpha: [0.0, 0.4, 0.6, 0.8, 1.0]
seeds: 10
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

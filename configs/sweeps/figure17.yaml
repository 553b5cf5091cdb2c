# Report Figure 17: uniform against prioritized replay (alpha 0.6), ten seeds each, the same
# seeds for both.
name: figure17
base: ../figure16.yaml
grid:
  replay.prioritized: [false, true]
seeds: 10
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

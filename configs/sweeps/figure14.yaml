# Report Figure 14: the network of 12% of the tabular parameters, five seeds.
name: figure14
base: ../figure14.yaml
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

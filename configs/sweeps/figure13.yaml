# Report Figure 13: the deep network, five seeds.
name: figure13
base: ../figure13.yaml
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 500M}

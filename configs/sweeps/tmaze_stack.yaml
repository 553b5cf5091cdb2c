# The T-maze memory task with frame stacks of 1, 8 and 11 observations (11: the cue is in the
# stack at the junction); five seeds.
name: tmaze_stack
base: ../tmaze_stack.yaml
grid:
  observation.history: [1, 8, 11]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

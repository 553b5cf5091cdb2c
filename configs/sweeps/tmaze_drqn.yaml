# The T-maze memory task, recurrent: whole episodes replayed, and chunks of 8 steps with 8 of
# burn-in (truncated backpropagation through time shorter than the cue's distance); five seeds.
name: tmaze_drqn
base: ../tmaze_drqn.yaml
groups:
  - algorithm.sequence_length: [16, 8]
    algorithm.burn_in: [0, 8]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

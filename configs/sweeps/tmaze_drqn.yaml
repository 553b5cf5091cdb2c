# The T-maze memory task, recurrent: whole episodes replayed (one-step and lambda-return
# targets), and chunks of 8 steps with 8 of burn-in (truncated backpropagation through time
# shorter than the cue's distance); five seeds.
name: tmaze_drqn
base: ../tmaze_drqn.yaml
groups:
  - algorithm.sequence_length: [16, 16, 8]
    algorithm.burn_in: [0, 0, 8]
    algorithm.td_lambda: [0, 0.8, 0]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

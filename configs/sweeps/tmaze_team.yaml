# The T-maze memory task for the team learners (a team of one): iql, vdn and qmix with a gru in
# the shared utility network (whole episodes replayed) and without; five seeds.
name: tmaze_team
base: ../tmaze_vdn.yaml
grid:
  algorithm.type: [iql, vdn, qmix]
groups:
  - network.layers:
      - [{dense: 32, activation: relu}, {gru: 32}]
      - [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
    algorithm.sequence_length: [16, 0]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

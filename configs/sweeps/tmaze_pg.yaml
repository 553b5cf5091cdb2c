# The T-maze memory task for the actor-critic: a gru actor, and the same actor with a dense layer
# in the gru's place; five seeds.
name: tmaze_pg
base: ../tmaze_pg.yaml
grid:
  network.layers:
    - [{dense: 32, activation: relu}, {gru: 32}]
    - [{dense: 32, activation: relu}, {dense: 32, activation: relu}]
seeds: 5
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 500M}

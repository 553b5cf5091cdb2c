# The price of limited communication for the CNN learner on maps (configs/uav_team6x6_cnn.yaml):
# age maps and team-mates exchanged only over links of 200 m (two cells; relays join the rest)
# and 0 m (each vehicle knows only what it saw itself), no penalty for unlinked vehicles. Its
# unlimited row is uav_team6x6_cnn.
name: uav_team6x6_cnn_comm
base: ../uav_team6x6_cnn.yaml
grid:
  environment.communication: [range]
  environment.comm_penalty: [0]
  environment.comm_range: [200, 0]
seeds: 3
slurm: {time: "00:30:00", cpus_per_task: 1, mem: 2G}

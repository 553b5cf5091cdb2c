# The price of limited communication: VDN on feature vectors (configs/uav_team6x6.yaml) when
# the vehicles exchange their age maps only over links of 10 km (the whole area: every belief
# is the truth), 200 m (two cells; relays join the rest) and 0 m (each vehicle knows only what
# it saw itself). No penalty for unlinked vehicles, so the rewards are those of uav_team6x6.
name: uav_team6x6_comm
base: ../uav_team6x6.yaml
grid:
  environment.communication: [range]
  environment.comm_penalty: [0]
  environment.comm_range: [10000, 200, 0]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

# The feed-forward actor-critic of configs/uav_area10_pg.yaml under the limited communication
# of configs/uav_area10_pg_gru.yaml (links of 0 and 200 m, no penalty), after 30,000 and 100,000
# decisions; three seeds.
name: uav_area10_pg_comm
base: ../uav_area10_pg.yaml
grid:
  algorithm.total_steps: [30000, 100000]
  environment.communication: [range]
  environment.comm_penalty: [0]
  environment.comm_range: [0, 200]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

# The gru actor-critic of configs/uav_area10_pg_gru.yaml (four vehicles over 10 x 10 cells) at
# links of 0 and 200 m, after 30,000 and 100,000 decisions; three seeds.
name: uav_area10_pg_gru
base: ../uav_area10_pg_gru.yaml
grid:
  algorithm.total_steps: [30000, 100000]
  environment.comm_range: [0, 200]
seeds: 3
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

# The factorized actor-critic in the UAV scale table, 2, 4 and 8 vehicles, five seeds.
name: scale_uav_pg
base: ../scale_uav_pg.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor", "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,multirotor"]
seeds: 5
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

# Team size against cost for the UAV team: 2, 4 and 8 vehicles of mixed types, iql, vdn and
# qmix, five seeds (scale_uav_pg and scale_uav_dqn hold the other learners).
name: scale_uav
base: ../scale_uav.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor", "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.type: [iql, vdn, qmix]
seeds: 5
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

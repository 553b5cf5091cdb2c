# The joint-action DQN in the UAV scale table where it runs: 36 and 1,296 joint actions (8
# vehicles would need 6^8 = 1,679,616 outputs; refused).
name: scale_uav_dqn
base: ../scale_uav.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.type: [dqn]
seeds: 5
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 1G}

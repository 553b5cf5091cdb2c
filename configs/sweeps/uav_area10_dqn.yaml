# The joint-action DQN on the 10 x 10 mission where it runs: 36 and 1,296 joint actions (8
# vehicles would need 6^8 outputs and are refused).
name: uav_area10_dqn
base: ../uav_area10.yaml
grid:
  environment.team: ["multirotor,helicopter", "multirotor,helicopter,fixed_wing,multirotor"]
  algorithm.type: [dqn]
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

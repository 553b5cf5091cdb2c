# Value normalisation on the 10 x 10 mission: VDN with four vehicles (the n = 4 team, budget and
# seeds of uav_area10), alone and with a state value V(s), with PopArt on the trained values
# (algorithm.value_normalization) against without.
name: uav_area10_popart
base: ../uav_area10.yaml
grid:
  algorithm.state_value: [0, 64]
  algorithm.value_normalization: [false, true]
set:
  environment.team: "multirotor,helicopter,fixed_wing,multirotor"
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

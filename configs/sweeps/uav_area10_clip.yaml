# Gradient clipping on the 10 x 10 mission: VDN with a state value V(s) (uav_area10_state_value's
# learner, its n = 4 team, budget and seeds) with the gradient's global norm clipped to 1 and 10
# against no clipping (optimizer.clip_norm 0, the shipped configs' setting).
name: uav_area10_clip
base: ../uav_area10.yaml
grid:
  optimizer.clip_norm: [0, 1, 10]
set:
  environment.team: "multirotor,helicopter,fixed_wing,multirotor"
  algorithm.state_value: 64
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

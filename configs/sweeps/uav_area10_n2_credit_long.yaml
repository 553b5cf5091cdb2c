# Two vehicles over the 10 x 10 mission with ten times uav_area10's budget: independent
# Q-learners each on its own credit (uav_area10_credit's learner), 300,000 decisions, the
# schedules and replay memory of uav_area10_n2_state_value_long.
name: uav_area10_n2_credit_long
base: ../uav_area10.yaml
grid:
  environment.team: ["multirotor,helicopter"]
set:
  algorithm.type: iql
  algorithm.credit: true
  algorithm.reward: own
  algorithm.total_steps: 300000
  # The rate decays over 295,000 updates, as first run (the base's fraction: all 299,500).
  optimizer.decay_fraction: 0
  optimizer.decay_steps: 295000
  replay.capacity: 100000
  evaluation.every: 50000
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

# Two vehicles over the 10 x 10 mission with ten times uav_area10's budget: VDN with a state value
# V(s) (uav_area10_state_value's learner), 300,000 decisions, its schedules stretched in
# proportion (epsilon over the first 40%, the learning rate's decay over the run) and a replay
# memory of 100,000; the two vehicles lose to the patrol within 30,000 decisions
# (docs/results.md, "The surveillance mission at the report's scale").
name: uav_area10_n2_state_value_long
base: ../uav_area10.yaml
grid:
  environment.team: ["multirotor,helicopter"]
set:
  algorithm.type: vdn
  algorithm.state_value: 64
  algorithm.total_steps: 300000
  # The rate decays over 295,000 updates, as first run (the base's fraction: all 299,500).
  optimizer.decay_fraction: 0
  optimizer.decay_steps: 295000
  replay.capacity: 100000
  evaluation.every: 50000
seeds: 3
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 1G}

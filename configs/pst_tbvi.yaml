# Trajectory-based value iteration (Algorithm 2) on persistent search and track with two UAVs,
# as in RLPy's PST experiments: tabular here, or linear over a one-hot per UAV variable
# (location, fuel, actuator, sensor, and a bias):
#   marl-run configs/pst_tbvi.yaml algorithm.representation=linear
# Trajectories are capped at 100 steps (gamma^100 < 3e-5); the exact value of the final greedy
# policy (policy_value in summary.json) is judged against V*(start) = 61.2288.
experiment: {name: pst_tbvi, seed: 0}
environment: {type: pst, agents: 2, max_steps: 100}
algorithm:
  type: tbvi
  gamma: 0.9
  epsilon: 0.1
  samples: 0
  q_init: 200   # optimistic: at least the best return, 20 / (1 - 0.9)
  threshold: 0.01
  consecutive: 100
  max_trajectories: 100000
evaluation: {episodes: 20, every: 1000}

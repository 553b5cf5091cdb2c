# The report's BlocksWorld (Figures 2 and 3): n blocks on n slots, 10% drops to a neighbouring
# slot, goal one ordered tower on the first slot. blocks: 6 (332,640 states) also solves.
experiment: {name: blocksworld, seed: 0}
environment:
  type: blocksworld
  variant: report
  blocks: 5
  drop: 0.1
  goal_reward: 1.0
  step_reward: -0.01
algorithm: {type: value_iteration, gamma: 0.95}
evaluation: {episodes: 1000}

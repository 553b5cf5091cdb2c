# The factorized actor-critic (PPO, GAE) on 2-agent 5x5 Rendezvous (the setting of
# configs/team_rendezvous.yaml). Decentralized execution (MAPPO): the agents share one actor on
# their own observation and id, 5 outputs; the critic sees the global state. With
# algorithm.execution=centralized one actor on the global state has a softmax head per agent
# (report Figure 18: 2 x 5 outputs instead of 5^2). The entropy bonus of 0.05 keeps both meeting
# points explored; with 0.01 the policy settles on the near one (0.4) within 5,000 steps. The
# tighter clip (0.1, not PPO's usual 0.2) matters for the centralized actor, whose ratio is the
# product of both heads': with 0.2 it stalled near 0.28 on 4 of 5 seeds.
experiment: {name: pg_rendezvous, seed: 0}
environment:
  type: rendezvous
  map: maps/rendezvous5x5.txt
  agents: 2
  view_radius: 10
algorithm:
  type: policy_gradient
  gamma: 0.95
  total_steps: 150000
  rollout_steps: 256
  gae_lambda: 0.95
  entropy_coef: 0.05
  clip: 0.1
  epochs: 4
  minibatches: 4
  tolerance: 0.02
network:
  layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]
optimizer: {type: adam, learning_rate: 0.0005}
evaluation: {episodes: 100, every: 5000}

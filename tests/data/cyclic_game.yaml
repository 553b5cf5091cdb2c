# A two-stage game whose stage 1 leads back to stage 0 on (1, 1): refused, since a play could
# never end (issue: every learner and planner hung on it).
agents: 2
stages:
  - payoff: [[0, 0], [0, 1]]
    next: 1
  - payoff: [[1, 0], [0, 0]]
    next: [[-1, -1], [-1, 0]]

agents: 2
stages:
  - payoff: [[1, 2], [3, 4]]
    next: [[0, 1], [1, -2]]

# The climbing game (Claus & Boutilier 1998, Table 1): the optimum (a0, a0) = 11 sits next to
# the -30 penalties, so independent learners drift to the safe (a1, a1) = 7 or (a2, a2) = 5.
name: climbing
source: Claus and Boutilier, The dynamics of reinforcement learning in cooperative multiagent systems, AAAI 1998
agents: 2
stages:
  - payoff: [[11, -30, 0],
             [-30, 7, 6],
             [0, 0, 5]]

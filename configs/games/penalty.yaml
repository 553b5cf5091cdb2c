# The penalty game with k = -10 (Claus & Boutilier 1998, Table 2): two optima, (a0, a0) and
# (a2, a2), worth 10; miscoordinating between them costs k.
name: penalty
source: Claus and Boutilier, The dynamics of reinforcement learning in cooperative multiagent systems, AAAI 1998
agents: 2
stages:
  - payoff: [[10, 0, -10],
             [0, 2, 0],
             [-10, 0, 10]]

# The two-step game of QMIX (Rashid et al. 2018, Figure 3): agent 0's first action picks
# state 2A (every joint action pays 7) or 2B (only (a1, a1) pays 8). The optimum is 8 with
# agent 0 choosing 2B; VDN's additive Q cannot represent 2B's payoff and settles for 7.
name: two_step
source: Rashid et al., QMIX, ICML 2018, section 6.1
agents: 2
stages:
  - payoff: [[0, 0], [0, 0]]
    next: [[1, 1], [2, 2]]
  - payoff: [[7, 7], [7, 7]]
  - payoff: [[0, 1], [1, 8]]

# Persistent search and track (RLPy's PST; Redding et al. 2011) with two UAVs, solved exactly by
# value iteration on the compiled joint model: 176^2 = 30,976 joint states, 3^2 joint actions.
# V*(start) = 61.2288 at gamma 0.9; policy.txt shows the patrol it settles into.
experiment: {name: pst2, seed: 0}
environment: {type: pst, agents: 2}
algorithm: {type: value_iteration, gamma: 0.9, eta: 1.0e-12, max_iterations: 1000}
evaluation: {episodes: 100, every: 1000}

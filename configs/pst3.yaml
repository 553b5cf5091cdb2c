# Persistent search and track with three UAVs, solved exactly: 176^3 = 5.45 million joint states
# x 27 joint actions do not fit a compiled model (147 million rows), so value iteration takes the
# expectation one UAV at a time (factored_value_iteration) and stores the value vectors only.
# V*(start) = 91.0183 at gamma 0.9, about 25 s on two cores. The same config solves n = 1 and 2
# (environment.agents=2 gives the compiled model's values to 1e-12).
experiment: {name: pst3, seed: 0}
environment: {type: pst, agents: 3}
algorithm: {type: factored_value_iteration, gamma: 0.9, eta: 1.0e-12}
evaluation: {episodes: 100}

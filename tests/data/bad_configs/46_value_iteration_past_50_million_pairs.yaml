# Value iteration over 147 million state-action pairs: past the 50 million it takes, though the
# memory might allow it (a sweep would take minutes and the model gigabytes).
experiment: {name: bad}
environment: {type: pst, agents: 3}
algorithm: {type: value_iteration, gamma: 0.9}

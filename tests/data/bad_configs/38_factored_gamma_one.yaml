# Value iteration on PST with gamma 1 would never converge (surveillance pays forever).
experiment: {name: bad}
environment: {type: pst, agents: 2}
algorithm: {type: factored_value_iteration, gamma: 1}

# targets is at most 16.
experiment: {name: bad}
environment: {type: pst, agents: 2, targets: 17}
algorithm: {type: value_iteration}

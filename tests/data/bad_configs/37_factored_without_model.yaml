# factored_value_iteration needs per-agent transitions, which GridWorld does not expose.
experiment: {name: bad}
environment: {type: gridworld, map: ../../../configs/maps/4x3.txt}
algorithm: {type: factored_value_iteration}

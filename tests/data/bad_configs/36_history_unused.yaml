# observation.history changes what the agents see; dqn learns from the global state only.
experiment: {name: bad}
environment: {type: matrix_game, game: ../../../configs/games/climbing.yaml}
algorithm: {type: dqn, total_steps: 10}
observation: {history: 2}

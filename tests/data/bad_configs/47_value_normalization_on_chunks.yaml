# PopArt for the team learners rescales single-transition targets; chunks of episodes (a gru, or
# td_lambda) have none of it yet, so the key is refused rather than ignored.
experiment: {name: bad}
environment: {type: matrix_game, game: ../../../configs/games/two_step.yaml}
algorithm: {type: vdn, total_steps: 10, td_lambda: 0.5, value_normalization: true}

# Stage 1 leads back to stage 0 after the joint action (1, 1): a play could never end.
experiment: {name: bad}
environment: {type: matrix_game, game: ../cyclic_game.yaml}
algorithm: {type: vdn, total_steps: 200, learning_starts: 50}

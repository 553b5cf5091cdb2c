# The game file's own error, with the config key that named it.
experiment: {name: bad}
environment:
  type: matrix_game
  game: ../bad_game.yaml
algorithm: {type: vdn, total_steps: 10}

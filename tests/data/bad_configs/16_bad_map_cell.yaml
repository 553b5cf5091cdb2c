experiment:
  name: bad
environment:
  type: gridworld
  map: ../maps/bad_cell.txt
algorithm:
  type: value_iteration

multirotor:
  mass: 1.5
  max_sped: 12

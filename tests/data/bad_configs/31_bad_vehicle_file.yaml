experiment:
  name: bad
environment:
  type: uav_team
  vehicles: ../bad_vehicles.yaml
algorithm:
  type: baseline

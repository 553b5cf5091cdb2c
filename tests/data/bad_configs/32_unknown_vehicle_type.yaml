experiment:
  name: bad
environment:
  type: uav_team
  vehicles: ../../../configs/vehicles.yaml
  team: multirotor,blimp
algorithm:
  type: baseline

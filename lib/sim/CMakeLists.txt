add_library(marl_sim OBJECT
  attitude.cpp
  fixed_wing.cpp
  free_body.cpp
  helicopter.cpp
  multirotor.cpp
  trajectory.cpp
  uav_team.cpp
  vehicle.cpp
  vehicle_file.cpp
  wind.cpp
  world.cpp)
target_link_libraries(marl_sim PUBLIC marl_core PkgConfig::ODE Eigen3::Eigen
                      PRIVATE marl_options)

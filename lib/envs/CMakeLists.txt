add_library(marl_envs OBJECT
  grid_map.cpp
  blocksworld.cpp
  cartpole.cpp
  gridworld.cpp
  rendezvous.cpp)
target_link_libraries(marl_envs PUBLIC marl_core PRIVATE marl_options)

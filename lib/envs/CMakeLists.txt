add_library(marl_envs OBJECT
  blocksworld.cpp
  cartpole.cpp
  grid_map.cpp
  gridworld.cpp
  matrix_game.cpp
  observation_history.cpp
  pst.cpp
  rendezvous.cpp
  stacks.cpp
  tmaze.cpp)
target_link_libraries(marl_envs PUBLIC marl_core PRIVATE marl_options)

add_executable(blocksworld-states main.cpp)
marl_program(blocksworld-states marl_envs)
set_target_properties(blocksworld-states PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

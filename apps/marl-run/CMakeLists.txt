add_executable(marl-run main.cpp)
marl_link_components(marl-run)
set_target_properties(marl-run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

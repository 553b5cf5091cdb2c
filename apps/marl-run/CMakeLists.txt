add_executable(marl-run main.cpp)
marl_program(marl-run ${MARL_ALL_MODULES})
set_target_properties(marl-run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

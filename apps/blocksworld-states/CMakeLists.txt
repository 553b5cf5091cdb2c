add_executable(blocksworld-states main.cpp)
marl_link_components(blocksworld-states)
set_target_properties(blocksworld-states PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

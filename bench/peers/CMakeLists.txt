# The libtorch peers of marl-run's DQN and CNN update (bench/peers/README.md), built only with
# -DMARL_BUILD_PEERS=ON: Debian's libtorch-dev is large and nothing else needs it
# (scripts/setup-deps.sh --peers installs it).
find_package(Torch QUIET)
if(NOT TORCH_FOUND)
  marl_missing("libtorch (TorchConfig.cmake)" libtorch-dev)
endif()
add_executable(dqn_libtorch dqn_libtorch.cpp)
target_link_libraries(dqn_libtorch PRIVATE ${TORCH_LIBRARIES} marl_options)
set_target_properties(dqn_libtorch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(cnn_update_libtorch cnn_update_libtorch.cpp)
target_link_libraries(cnn_update_libtorch PRIVATE ${TORCH_LIBRARIES} marl_options)
set_target_properties(cnn_update_libtorch PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                     ${CMAKE_BINARY_DIR}/bench)

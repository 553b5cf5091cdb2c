include(GoogleTest)

add_executable(marl_tests
  alloc_counter.cpp
  core/test_fields.cpp
  rl/test_learner_parts.cpp
  test_blocksworld.cpp
  test_cli.cpp
  test_nn_gradients.cpp
  test_nn_model.cpp
  test_nn_training.cpp
  test_config.cpp
  test_dqn.cpp
  test_gridworld.cpp
  test_replay.cpp
  test_render.cpp
  test_results.cpp
  test_rng.cpp
  test_sim.cpp
  test_uav_team.cpp
  test_tabular_models.cpp
  test_tbvi.cpp
  test_value_iteration.cpp)
marl_link_components(marl_tests)
target_include_directories(marl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(marl_tests PRIVATE GTest::gtest_main)
target_compile_definitions(marl_tests PRIVATE
  MARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MARL_RUN_BINARY="$<TARGET_FILE:marl-run>")
add_dependencies(marl_tests marl-run)
gtest_discover_tests(marl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

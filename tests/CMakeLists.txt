include(GoogleTest)

# The tests mirror the source tree: tests/<module>/ holds the tests of lib/<module>/ (apps/
# the command line); tests/examples/ holds the how-to examples of docs/design.md, compiled and
# checked here. test_support.hpp is the one helper header.
add_executable(marl_tests
  alloc_counter.cpp
  apps/test_marl_run.cpp
  apps/test_marl_run_failures.cpp
  apps/test_marl_run_resume.cpp
  core/test_checkpoint.cpp
  core/test_config.cpp
  core/test_cpu.cpp
  core/test_evaluation.cpp
  core/test_fields.cpp
  core/test_joint_action_space.cpp
  core/test_observed_environment.cpp
  core/test_overlap.cpp
  core/test_registry.cpp
  core/test_results.cpp
  core/test_rng.cpp
  core/test_vector_environment.cpp
  envs/test_blocksworld.cpp
  envs/test_cartpole.cpp
  envs/test_every_environment.cpp
  envs/test_gridworld.cpp
  envs/test_matrix_game.cpp
  envs/test_observation_history.cpp
  envs/test_pst.cpp
  envs/test_rendezvous.cpp
  envs/test_tmaze.cpp
  examples/example_environment.cpp
  examples/example_learner.cpp
  examples/example_mixer.cpp
  examples/example_section.cpp
  examples/example_vehicle.cpp
  examples/test_examples.cpp
  marl/test_decentralized_policy.cpp
  marl/test_policy_gradient.cpp
  marl/test_policy_heads.cpp
  marl/test_central_value.cpp
  marl/test_qmix_mixer.cpp
  marl/test_mixer.cpp
  marl/test_team_q_learner.cpp
  marl/test_team_replay.cpp
  nn/test_conv_kernels.cpp
  nn/test_dense_kernels.cpp
  nn/test_gradients.cpp
  nn/test_gru.cpp
  nn/test_model.cpp
  nn/test_training.cpp
  render/test_render.cpp
  rl/test_dqn.cpp
  rl/test_exact_policy_value.cpp
  rl/test_factored_value_iteration.cpp
  rl/test_learner_parts.cpp
  rl/test_n_step.cpp
  rl/test_nfq.cpp
  rl/test_replay.cpp
  rl/test_sequence_replay.cpp
  rl/test_tbvi.cpp
  rl/test_value_iteration.cpp
  sim/test_fixed_wing.cpp
  sim/test_free_body.cpp
  sim/test_trajectory.cpp
  sim/test_uav_team.cpp
  sim/test_wind.cpp
  sim/test_world.cpp)
marl_program(marl_tests ${MARL_ALL_MODULES})
target_include_directories(marl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(marl_tests PRIVATE GTest::gtest_main OpenCV::videoio)
target_compile_definitions(marl_tests PRIVATE
  MARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MARL_RUN_BINARY="$<TARGET_FILE:marl-run>")
add_dependencies(marl_tests marl-run)
gtest_discover_tests(marl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# libFuzzer targets of the input loaders (MARL_FUZZ=ON, clang): scripts/fuzz.sh runs them.
if(MARL_FUZZ)
  foreach(target fuzz_config fuzz_grid_map fuzz_game_file fuzz_model_file fuzz_vehicle_file
                 fuzz_checkpoint)
    add_executable(${target} fuzz/${target}.cpp)
    marl_program(${target} ${MARL_ALL_MODULES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE MARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

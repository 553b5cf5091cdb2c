add_library(marl_core STATIC
  algorithm.cpp
  config.cpp
  decorators.cpp
  error.cpp
  evaluation.cpp
  experiment.cpp
  factored_model.cpp
  fields.cpp
  joint_action_space.cpp
  memory.cpp
  floating_point.cpp
  progress.cpp
  results.cpp
  rng.cpp
  schema.cpp
  sections.cpp
  text.cpp
  ${MARL_VERSION_CPP})
add_dependencies(marl_core marl_version_stamp)
target_include_directories(marl_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(marl_core PUBLIC ${MARL_YAML_TARGET} PRIVATE marl_options)

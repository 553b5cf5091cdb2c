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
  observed_environment.cpp
  overlap.cpp
  floating_point.cpp
  foreign_names.cpp
  progress.cpp
  registry.cpp
  results.cpp
  rng.cpp
  schema.cpp
  sections.cpp
  text.cpp
  vector_environment.cpp
  ${MARL_VERSION_CPP})
add_dependencies(marl_core marl_version_stamp)
target_include_directories(marl_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(marl_core PUBLIC ${MARL_YAML_TARGET} PRIVATE marl_options)

# The processor check runs before anything else in every program, so it is compiled for the
# baseline processor; its table of what the build uses is compiled with the build's flags. An
# OBJECT library, so the check (referenced by nothing) reaches every program (see marl_program).
add_library(marl_cpu OBJECT cpu.cpp cpu_build.cpp)
target_include_directories(marl_cpu PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(marl_cpu PRIVATE marl_options)
target_compile_definitions(marl_cpu PRIVATE MARL_ARCH_NAME="${MARL_ARCH}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(cpu.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()

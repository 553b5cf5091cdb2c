# lib/core/version.cpp is regenerated at every build (written only when it changes), so the
# commit recorded in summary.json is the one the binary was built from.
set(MARL_VERSION_CPP "${CMAKE_BINARY_DIR}/generated/marl_version.cpp")
add_custom_target(marl_version_stamp
  BYPRODUCTS "${MARL_VERSION_CPP}"
  COMMAND "${CMAKE_COMMAND}" -DOUT="${MARL_VERSION_CPP}" -DSRC="${CMAKE_SOURCE_DIR}"
          -DVERSION="${PROJECT_VERSION}" -P "${CMAKE_SOURCE_DIR}/cmake/WriteVersion.cmake"
  COMMENT "Recording the source commit")

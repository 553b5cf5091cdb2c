# Every dependency comes from a Debian package; a missing one stops the configure step with the
# name of the package to install (scripts/setup-deps.sh installs them all).

function(marl_missing what package)
  message(FATAL_ERROR
    "marl-run: ${what} was not found. Install it with:\n"
    "  sudo apt-get install --no-install-recommends ${package}\n"
    "or run scripts/setup-deps.sh, which installs every dependency.")
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  marl_missing("Eigen 3.4" libeigen3-dev)
endif()

find_package(yaml-cpp QUIET)
if(TARGET yaml-cpp::yaml-cpp)
  set(MARL_YAML_TARGET yaml-cpp::yaml-cpp)
elseif(TARGET yaml-cpp)
  set(MARL_YAML_TARGET yaml-cpp)
else()
  marl_missing("yaml-cpp" libyaml-cpp-dev)
endif()

# ODE from Debian has no CMake config, only pkg-config.
find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  marl_missing("pkg-config" pkg-config)
endif()
pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
if(NOT ODE_FOUND)
  marl_missing("Open Dynamics Engine (ode.pc)" libode-dev)
endif()

# OpenCV: only the component packages we use are installed (libopencv-dev pulls in about a
# hundred more packages). They ship neither a CMake config nor a pkg-config file, so each module
# is located by hand and exposed as OpenCV::<module>.
find_path(MARL_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
if(NOT MARL_OPENCV_INCLUDE_DIR)
  marl_missing("OpenCV core headers" libopencv-core-dev)
endif()
foreach(module core imgproc imgcodecs videoio)
  find_library(MARL_OPENCV_${module}_LIBRARY opencv_${module})
  if(NOT MARL_OPENCV_${module}_LIBRARY OR NOT EXISTS "${MARL_OPENCV_INCLUDE_DIR}/opencv2/${module}.hpp")
    marl_missing("OpenCV module '${module}'" libopencv-${module}-dev)
  endif()
  add_library(OpenCV::${module} SHARED IMPORTED)
  set_target_properties(OpenCV::${module} PROPERTIES
    IMPORTED_LOCATION "${MARL_OPENCV_${module}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MARL_OPENCV_INCLUDE_DIR}")
endforeach()
set_property(TARGET OpenCV::imgproc PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::core)
set_property(TARGET OpenCV::imgcodecs PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgproc)
set_property(TARGET OpenCV::videoio PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgcodecs)

if(MARL_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT TARGET GTest::gtest_main)
    marl_missing("GoogleTest" "libgtest-dev googletest")
  endif()
endif()
if(MARL_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(NOT TARGET benchmark::benchmark)
    marl_missing("Google Benchmark" libbenchmark-dev)
  endif()
endif()

# Whether the marl_run Python module is built (MARL_PYTHON_MODULE), by MARL_BUILD_PYTHON: it
# needs pybind11 (pybind11-dev) and the headers of the interpreter it is for (python3-dev),
# Debian's /usr/bin/python3 by default (Python_EXECUTABLE chooses another). Instrumented builds
# (the sanitizers, the fuzzers) leave it out: their extension would not load into an interpreter
# built without them.
set(MARL_PYTHON_MODULE OFF)
if(MARL_BUILD_PYTHON STREQUAL "OFF" OR MARL_SANITIZE OR MARL_FUZZ)
  if(MARL_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MARL_BUILD_PYTHON=ON: the Python module cannot be built with "
                        "MARL_SANITIZE or MARL_FUZZ")
  endif()
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  if(MARL_BUILD_PYTHON STREQUAL "ON")
    marl_missing("pybind11 or the Python headers" "pybind11-dev python3-dev")
  endif()
  message(STATUS "marl-run: no pybind11 or Python headers (pybind11-dev, python3-dev): the "
                 "Python module is not built")
  return()
endif()
set(MARL_PYTHON_MODULE ON)
message(STATUS "marl-run: the Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
# Every module's objects go into the extension too: position-independent code, whose calls
# within a library may still be inlined (the program's code is the same as without it).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(marl_options INTERFACE -fno-semantic-interposition)
endif()

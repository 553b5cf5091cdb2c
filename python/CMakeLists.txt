# The marl_run Python package: the pybind11 extension _core and the package's Python files, put
# together in <build>/python/marl_run, so that PYTHONPATH=<build>/python imports it from the
# build tree; `cmake --install` puts it in <prefix>/lib/python3/dist-packages.
pybind11_add_module(marl_run_core MODULE NO_EXTRAS core.cpp)
marl_program(marl_run_core ${MARL_ALL_MODULES})
set_target_properties(marl_run_core PROPERTIES OUTPUT_NAME _core CXX_VISIBILITY_PRESET hidden
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/marl_run)
set(MARL_PYTHON_FILES marl_run/__init__.py)
set(_copied)
foreach(file ${MARL_PYTHON_FILES})
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/python/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${file}
            ${CMAKE_BINARY_DIR}/python/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND _copied ${CMAKE_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(marl_run_python ALL DEPENDS ${_copied})
add_dependencies(marl_run_core marl_run_python)

include(GNUInstallDirs)
set(MARL_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "where cmake --install puts the marl_run package, relative to the prefix")
# OPTIONAL: a build of marl-run alone (the quickstart's) installs marl-run without the package.
install(TARGETS marl_run_core LIBRARY DESTINATION ${MARL_PYTHON_INSTALL_DIR}/marl_run OPTIONAL)
install(FILES ${_copied} DESTINATION ${MARL_PYTHON_INSTALL_DIR}/marl_run OPTIONAL)

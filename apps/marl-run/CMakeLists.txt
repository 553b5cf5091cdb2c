# The 3-D viewer's page and script (viewer/) and the three.js pinned by viewer/package-lock.json
# are built into marl-run; scripts/setup-deps.sh runs `npm ci` in viewer/.
set(MARL_VIEWER_DIR ${PROJECT_SOURCE_DIR}/viewer)
set(MARL_THREE_JS ${MARL_VIEWER_DIR}/node_modules/three/build/three.min.js)
set(MARL_THREE_VERSION 0.149.0)
if(NOT EXISTS ${MARL_VIEWER_DIR}/node_modules/three/package.json)
  message(FATAL_ERROR "viewer/node_modules/three is missing: scripts/setup-deps.sh installs it "
                      "(npm ci in viewer/)")
endif()
file(READ ${MARL_VIEWER_DIR}/node_modules/three/package.json MARL_THREE_PACKAGE)
string(REGEX MATCH "\"version\": \"([0-9.]+)\"" _ "${MARL_THREE_PACKAGE}")
if(NOT CMAKE_MATCH_1 STREQUAL MARL_THREE_VERSION)
  message(FATAL_ERROR "viewer/node_modules has three ${CMAKE_MATCH_1}, not the pinned "
                      "${MARL_THREE_VERSION}: run npm ci in viewer/ (scripts/setup-deps.sh)")
endif()

add_executable(marl-run main.cpp view.cpp viewer_assets.cpp)
marl_program(marl-run ${MARL_ALL_MODULES})
set_target_properties(marl-run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
include(GNUInstallDirs)
install(TARGETS marl-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_source_files_properties(
  viewer_assets.cpp PROPERTIES
  OBJECT_DEPENDS "${MARL_THREE_JS};${MARL_VIEWER_DIR}/viewer.js;${MARL_VIEWER_DIR}/viewer.html"
  COMPILE_DEFINITIONS "MARL_THREE_JS=\"${MARL_THREE_JS}\";MARL_VIEWER_JS=\"${MARL_VIEWER_DIR}/viewer.js\";MARL_VIEWER_HTML=\"${MARL_VIEWER_DIR}/viewer.html\"")

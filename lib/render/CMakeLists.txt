add_library(marl_render OBJECT
  draw_blocksworld.cpp
  draw_cartpole.cpp
  draw_gridworld.cpp
  draw_pst.cpp
  draw_rendezvous.cpp
  draw_uav_team.cpp
  frame.cpp
  media.cpp
  pixels.cpp
  sections.cpp
  video.cpp)
target_link_libraries(marl_render PUBLIC marl_core marl_envs marl_sim OpenCV::imgproc
                      ${CMAKE_DL_LIBS} PRIVATE marl_options)
# OpenCV's image and video I/O, loaded only when a video or PNG is written (render/media.hpp).
add_library(marl_media MODULE media_module.cpp)
target_include_directories(marl_media PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(marl_media PRIVATE OpenCV::imgcodecs OpenCV::videoio marl_options)
set_target_properties(marl_media PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                                            OUTPUT_NAME marl_media PREFIX lib)
# Where marl-run looks for it: beside itself (a copied build), where `cmake --install` puts it
# relative to the installed program, then where this build put it.
include(GNUInstallDirs)
install(TARGETS marl_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/marl-run)
file(RELATIVE_PATH MARL_MEDIA_INSTALLED ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/marl-run/libmarl_media.so)
target_compile_definitions(
  marl_render PRIVATE MARL_MEDIA_MODULE="$<TARGET_FILE:marl_media>"
                      MARL_MEDIA_INSTALLED="${MARL_MEDIA_INSTALLED}")

add_library(marl_render OBJECT
  draw_blocksworld.cpp
  draw_cartpole.cpp
  draw_gridworld.cpp
  draw_pst.cpp
  draw_rendezvous.cpp
  draw_uav_team.cpp
  frame.cpp
  pixels.cpp
  sections.cpp
  video.cpp)
target_link_libraries(marl_render PUBLIC marl_core marl_envs marl_sim OpenCV::imgproc
                      OpenCV::imgcodecs OpenCV::videoio PRIVATE marl_options)

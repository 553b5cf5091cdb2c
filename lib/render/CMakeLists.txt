add_library(marl_render OBJECT
  frame.cpp
  pixels.cpp
  sections.cpp
  video.cpp)
target_link_libraries(marl_render PUBLIC marl_core marl_envs marl_sim OpenCV::imgproc
                      OpenCV::imgcodecs OpenCV::videoio PRIVATE marl_options)
marl_component_module(marl_render)

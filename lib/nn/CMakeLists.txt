add_library(marl_nn OBJECT
  activation.cpp
  conv2d.cpp
  dense.cpp
  conv_kernels.cpp
  dense_kernels.cpp
  gru.cpp
  init.cpp
  loss.cpp
  network.cpp
  optimizer.cpp
  pooling.cpp
  sections.cpp
  serialization.cpp
  topology.cpp)
target_link_libraries(marl_nn PUBLIC marl_core Eigen3::Eigen PRIVATE marl_options)

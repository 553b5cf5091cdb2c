#pragma once

#include <Eigen/Core>
#include <string>

namespace marl::nn {

/// Activations and gradients are matrices with one column per sample (a whole minibatch at
/// once); a sample with a spatial shape is stored channel-major, (c, h, w) -> c * H * W + h * W +
/// w.
template <class T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using ConstRef = Eigen::Ref<const Matrix<T>>;
template <class T>
using MutRef = Eigen::Ref<Matrix<T>>;

struct Shape {
  int channels = 1;
  int height = 1;
  int width = 1;

  int size() const { return channels * height * width; }
  bool is_flat() const { return height == 1 && width == 1; }
  bool operator==(const Shape&) const = default;
  std::string to_string() const;
};

}  // namespace marl::nn

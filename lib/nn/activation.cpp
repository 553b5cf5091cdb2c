#include "nn/activation.hpp"

#include <stdexcept>

namespace marl::nn {

std::string Shape::to_string() const {
  if (is_flat()) return std::to_string(channels);
  return std::to_string(channels) + "x" + std::to_string(height) + "x" + std::to_string(width);
}

const std::vector<std::string>& activation_names() {
  static const std::vector<std::string> names = {"linear", "relu", "leaky_relu", "tanh", "sigmoid"};
  return names;
}

std::string activation_name(Activation a) {
  return activation_names()[static_cast<std::size_t>(a)];
}

ChoiceNames<Activation> activation_choices() {
  ChoiceNames<Activation> choices;
  const auto& names = activation_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    choices.emplace_back(names[i], static_cast<Activation>(i));
  }
  return choices;
}

Activation activation_from_name(const std::string& name) {
  const auto& names = activation_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<Activation>(i);
  }
  throw std::invalid_argument("unknown activation '" + name + "'");
}

template <class T>
void apply_activation(Activation a, T leaky_slope, MutRef<T> y) {
  auto v = y.array();
  switch (a) {
    case Activation::Linear:
      return;
    case Activation::Relu:
      v = v.max(T(0));
      return;
    case Activation::LeakyRelu:
      v = (v > T(0)).select(v, v * leaky_slope);
      return;
    case Activation::Tanh:
      v = v.tanh();
      return;
    case Activation::Sigmoid:
      v = T(1) / (T(1) + (-v).exp());
      return;
  }
}

template <class T>
void multiply_by_derivative(Activation a, T leaky_slope, ConstRef<T> y, MutRef<T> d) {
  if (a == Activation::Linear) return;
  if (a == Activation::Relu || a == Activation::LeakyRelu) {
    // Plain loops, so the compiler emits a branch-free vector blend: a data-dependent branch per
    // element costs more than everything else in a layer.
    const T below = a == Activation::Relu ? T(0) : leaky_slope;
    const Eigen::Index rows = y.rows();
    for (Eigen::Index c = 0; c < y.cols(); ++c) {
      const T* __restrict out = y.col(c).data();
      T* __restrict g = d.col(c).data();
      for (Eigen::Index i = 0; i < rows; ++i) {
        const T factor = out[i] > T(0) ? T(1) : below;  // selects constants: no trapping op
        g[i] *= factor;
      }
    }
    return;
  }
  auto g = d.array();
  const auto out = y.array();
  if (a == Activation::Tanh) {
    g = g * (T(1) - out * out);
  } else {
    g = g * out * (T(1) - out);
  }
}

template void apply_activation<float>(Activation, float, MutRef<float>);
template void apply_activation<double>(Activation, double, MutRef<double>);
template void multiply_by_derivative<float>(Activation, float, ConstRef<float>, MutRef<float>);
template void multiply_by_derivative<double>(Activation, double, ConstRef<double>, MutRef<double>);

}  // namespace marl::nn

#include "nn/loss.hpp"

#include <cmath>
#include <stdexcept>

namespace marl::nn {

namespace {
template <class T>
inline void element(LossKind kind, T delta, T e, T& loss, T& grad) {
  if (kind == LossKind::Huber && std::abs(e) > delta) {
    loss = delta * (std::abs(e) - delta / 2);
    grad = e > 0 ? delta : -delta;
  } else {
    loss = e * e / 2;
    grad = e;
  }
}
}  // namespace

template <class T>
T loss_and_gradient(const LossDef& loss, ConstRef<T> output, ConstRef<T> target,
                    std::span<const T> weights, std::span<const int> actions, MutRef<T> grad) {
  const Eigen::Index batch = output.cols();
  if (batch == 0) throw std::invalid_argument("loss of an empty batch");
  if (!weights.empty() && static_cast<Eigen::Index>(weights.size()) != batch) {
    throw std::invalid_argument("one weight per sample expected");
  }
  const T delta = static_cast<T>(loss.huber_delta);
  const T scale = T(1) / static_cast<T>(batch);
  T total = 0;
  if (actions.empty()) {
    if (target.rows() != output.rows() || target.cols() != batch) {
      throw std::invalid_argument("target and output shapes differ");
    }
    for (Eigen::Index d = 0; d < batch; ++d) {
      const T w = weights.empty() ? T(1) : weights[static_cast<std::size_t>(d)];
      for (Eigen::Index i = 0; i < output.rows(); ++i) {
        T l, g;
        element(loss.kind, delta, output(i, d) - target(i, d), l, g);
        total += w * l;
        grad(i, d) = w * g * scale;
      }
    }
  } else {
    if (static_cast<Eigen::Index>(actions.size()) != batch || target.rows() != 1 ||
        target.cols() != batch) {
      throw std::invalid_argument("masked loss needs one action and one target per sample");
    }
    grad.setZero();
    for (Eigen::Index d = 0; d < batch; ++d) {
      const int a = actions[static_cast<std::size_t>(d)];
      if (a < 0 || a >= output.rows()) throw std::out_of_range("masked loss action out of range");
      const T w = weights.empty() ? T(1) : weights[static_cast<std::size_t>(d)];
      T l, g;
      element(loss.kind, delta, output(a, d) - target(0, d), l, g);
      total += w * l;
      grad(a, d) = w * g * scale;
    }
  }
  return total * scale;
}

template float loss_and_gradient<float>(const LossDef&, ConstRef<float>, ConstRef<float>,
                                        std::span<const float>, std::span<const int>,
                                        MutRef<float>);
template double loss_and_gradient<double>(const LossDef&, ConstRef<double>, ConstRef<double>,
                                          std::span<const double>, std::span<const int>,
                                          MutRef<double>);

}  // namespace marl::nn

#pragma once

#include "nn/activation.hpp"
#include "nn/dense_kernels.hpp"
#include "nn/layer.hpp"

namespace marl::nn {

/// A `{dense: units, ...}` entry of a topology.
struct DenseDef {
  int units = 0;
  Activation activation = Activation::Linear;
  double leaky_slope = 0.01;
};

/// Fully connected: y = f(W x + b). Any input shape is taken as a flat vector.
template <class T>
class Dense final : public Layer<T> {
 public:
  Dense(const DenseDef& def, Shape input);
  Dense(int inputs, int outputs, Activation activation, T leaky_slope = T(0.01));
  static Shape output_shape(const DenseDef& def, const Params& options, Shape input);
  static double param_count(const DenseDef& def, Shape input) {
    return (static_cast<double>(input.size()) + 1) * def.units;
  }

  Shape output_shape() const override { return {outputs_, 1, 1}; }
  int num_params() const override { return outputs_ * inputs_ + outputs_; }
  long long forward_macs() const override { return static_cast<long long>(outputs_) * inputs_; }
  void bind(T* params, T* grads) override;
  void initialize(InitScheme scheme, Rng& rng) override;
  void forward(ConstRef<T> x, MutRef<T> y) override;
  void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) override;

 private:
  using Map = Eigen::Map<Matrix<T>>;
  using VecMap = Eigen::Map<Vector<T>>;
  int inputs_, outputs_;
  Activation activation_;
  T leaky_slope_;
  T* w_ = nullptr;  ///< outputs x inputs, column-major, then the bias
  T* dw_ = nullptr;
  kernels::Scratch<T>
      scratch_;  ///< a transposed W for the kernels of layers narrower than a packet
};

}  // namespace marl::nn

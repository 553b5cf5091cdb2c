#pragma once

#include "nn/activation.hpp"
#include "nn/layer.hpp"

namespace marl::nn {

/// 2-D convolution (cross-correlation, as in every deep-learning library) with square kernels,
/// stride and zero padding, by im2col: one matrix product for the whole batch,
/// (positions * batch x patch) times (patch x filters). The patch matrix is stored with positions
/// running fastest, so building it, scattering the products into channel-major outputs and the
/// reverse in backward are all contiguous runs.
struct ConvDef {
  int filters = 1;
  int kernel = 3;
  int stride = 1;
  int padding = 0;
  Activation activation = Activation::Linear;
  double leaky_slope = 0.01;
};

template <class T>
class Conv2D final : public Layer<T> {
 public:
  using Def = ConvDef;

  Conv2D(Def def, Shape input);
  static Shape output_shape(const Def& def, const Params& options, Shape input);
  static double param_count(const Def& def, Shape input) {
    return static_cast<double>(def.filters) * (input.channels * def.kernel * def.kernel + 1);
  }

  Shape output_shape() const override { return {def_.filters, out_h_, out_w_}; }
  int num_params() const override { return def_.filters * patch_ + def_.filters; }
  long long forward_macs() const override {
    return static_cast<long long>(def_.filters) * patch_ * out_h_ * out_w_;
  }
  void bind(T* params, T* grads) override;
  void initialize(InitScheme scheme, Rng& rng) override;
  void reserve(int batch) override;
  void forward(ConstRef<T> x, MutRef<T> y) override;
  void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) override;

 private:
  /// Patch matrix rows of one sample: element (p, r) at cols[r * stride + p].
  void im2col(const T* image, T* cols, Eigen::Index stride) const;
  void col2im_add(const T* cols, Eigen::Index stride, T* image) const;
  /// The output columns [lo, hi) whose input column ow * stride - padding + kj is inside the
  /// image.
  void valid_columns(int kj, int& lo, int& hi) const;

  Def def_;
  Shape input_;
  int out_h_, out_w_;
  int patch_;      ///< channels * kernel * kernel
  int positions_;  ///< out_h * out_w
  T* w_ = nullptr;
  T* dw_ = nullptr;
  Matrix<T> cols_;   ///< (positions * batch) x patch, kept from forward for the weight gradient
  Matrix<T> z_;      ///< (positions * batch) x filters: products, then their gradients
  Matrix<T> dcols_;  ///< (positions * batch) x patch
};

}  // namespace marl::nn

#pragma once

#include "nn/activation.hpp"
#include "nn/conv_kernels.hpp"
#include "nn/layer.hpp"

namespace marl::nn {

/// 2-D convolution (cross-correlation, as in every deep-learning library) with square kernels,
/// stride and zero padding, one sample at a time on the kernels of conv_kernels.hpp, which read
/// the image in place (no patch matrix). The input gradient of a stride-1 layer is the forward
/// kernel again: the correlation of the output gradient, padded by kernel - 1, with the kernels
/// rotated by 180 degrees and their channels and filters swapped.
///
/// Without padding, a channel that is one value over the whole image (an agent's index as a
/// plane of ones, a vehicle's energy level) adds that value times the sum of each filter's
/// weights on it to every output, so the forward folds it into the bias and correlates the other
/// channels only: the same sums in another order. The weight gradient of such a channel is the
/// value times the sum of the output gradients, the same for every kernel element.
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
  /// The elements of the buffers the constructor sizes (one sample's: the layer works a sample
  /// at a time), for the network's memory estimate.
  static double scratch_size(const Def& def, Shape input, int batch);

  Shape output_shape() const override { return {def_.filters, out_h_, out_w_}; }
  int num_params() const override { return def_.filters * patch_ + def_.filters; }
  long long forward_macs() const override {
    return static_cast<long long>(def_.filters) * patch_ * out_h_ * out_w_;
  }
  void bind(T* params, T* grads) override;
  void initialize(InitScheme scheme, Rng& rng) override;
  // Stride 1 only: the scatter of a strided layer's input gradient is channel-major.
  bool reads_position_major() const override { return def_.stride == 1; }
  bool writes_position_major() const override { return def_.stride == 1; }
  void set_layouts(bool input_position_major, bool output_position_major) override;
  void forward(ConstRef<T> x, MutRef<T> y) override;
  void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) override;

 private:
  using Buffer = kernels::Scratch<T>;
  /// The image of one sample as the kernels read it: `x` itself, or its zero-padded copy.
  const T* padded(const T* x);
  /// The weights (patch x fp, row-major) and bias (fp) with the filters padded to fp: the
  /// layer's own parameters when the filters fill whole packets.
  const T* packed_weights();
  /// Marks the constant channels of sample `s`'s (unpadded) image in constant_, and remembers
  /// them for the backward of this forward; whether it has any.
  bool find_constant_channels(const T* image, Eigen::Index s);
  /// The backward's: constant_ as the forward found it for sample `s`; whether it has any.
  bool recall_constant_channels(Eigen::Index s);
  /// The patch offsets of the channels constant_ does not mark (the cached set if unchanged).
  const kernels::ConvIndex& varying_index();
  /// Correlates one sample, its constant channels folded into the bias (see above).
  void correlate_sample(const T* image, Eigen::Index s, const T* wt, const T* bias, T* out);
  /// Adds one sample's weight gradient from its output gradient `dz` (positions x fp,
  /// position-major); its constant channels' go to constant_dw_, from the sums of dz.
  void add_weight_gradient(const T* image, Eigen::Index s, const T* dz, T* dwt);
  /// dwt += varying_dwt_, the rows of the varying channels the latter holds.
  void flush_varying_gradient(T* dwt);
  void input_gradient_by_correlation(MutRef<T> dy, MutRef<T> dx);
  void input_gradient_by_scatter(MutRef<T> dy, MutRef<T> dx);

  Def def_;
  Shape input_;
  int out_h_, out_w_;
  int patch_;      ///< channels * kernel * kernel
  int positions_;  ///< out_h * out_w
  Shape padded_;   ///< the input with its padding
  Eigen::Index fp_;
  kernels::ConvIndex index_;  ///< the forward's and the weight gradient's, on padded inputs
  kernels::Finish finish_;    ///< the activation the kernel applies as it stores (else none)
  T slope_;                   ///< a leaky ReLU's
  bool input_pm_ = false, output_pm_ = false;  ///< position-major input, output (layer.hpp)
  T* w_ = nullptr;
  T* dw_ = nullptr;
  Buffer image_, wt_, hwc_, dz_, dwt_;
  // Constant channels: the weights' sums per channel and filter (channels x fp), the bias of one
  // sample; the index of the varying channels of the last sample that had constant ones, and
  // their weights and accumulated weight gradient; one backward's sums of value x output
  // gradient per constant channel and filter (channels x fp).
  Buffer channel_sums_, folded_bias_, varying_wt_, varying_dwt_, dz_sums_, constant_dw_;
  kernels::ConvIndex varying_index_;
  std::vector<char> constant_, varying_of_;  ///< per channel: this sample's, and the cached set
  std::vector<char> constant_of_samples_;    ///< the last forward's constant_, sample-major
  bool varying_cached_ = false, varying_wt_valid_ = false, varying_dwt_open_ = false;
  bool channel_sums_valid_ = false;
  // The input gradient of a stride-1 layer as a correlation (see above); the outputs are
  // positions of the padded input and its channels are padded to whole packets (cp_).
  kernels::ConvIndex back_index_;
  Eigen::Index cp_ = 0;
  Buffer w_rotated_, dy_padded_, dx_hwc_;
};

}  // namespace marl::nn

#pragma once

#include <vector>

#include "nn/conv_kernels.hpp"
#include "nn/layer.hpp"

namespace marl::nn {

/// Max pooling per channel over size x size windows (stride defaults to the size: windows do not
/// overlap). The gradient goes to the first maximum of each window (row by row). The forward
/// runs position-major, a packet of channels per load (conv_kernels.hpp), between two
/// transposes where its neighbours are channel-major.
struct MaxPoolDef {
  int size = 0;
  int stride = 0;  ///< 0: the window size
};

template <class T>
class MaxPool final : public Layer<T> {
 public:
  MaxPool(const MaxPoolDef& def, Shape input);
  MaxPool(int size, int stride, Shape input);
  static Shape output_shape(const MaxPoolDef& def, const Params& options, Shape input);
  /// The elements of its buffers for `batch` samples: one sample's input and output
  /// position-major, and every sample's argmax.
  static double scratch_size(const MaxPoolDef& def, Shape input, int batch);

  Shape output_shape() const override { return {input_.channels, out_h_, out_w_}; }
  void reserve(int batch) override;
  bool reads_position_major() const override { return true; }
  bool writes_position_major() const override { return true; }
  void set_layouts(bool input_position_major, bool output_position_major) override {
    input_pm_ = input_position_major;
    output_pm_ = output_position_major;
  }
  void forward(ConstRef<T> x, MutRef<T> y) override;
  void backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) override;

 private:
  int size_, stride_;
  Shape input_;
  int out_h_, out_w_;
  Eigen::Index cp_;                            ///< channels rounded up to whole packets
  bool input_pm_ = false, output_pm_ = false;  ///< position-major input, output (layer.hpp)
  kernels::Scratch<T> in_hwc_, out_hwc_;       ///< one sample, position-major
  /// Per sample, position-major: the window element of each output's first maximum.
  kernels::Scratch<T> first_;
};

struct FlattenDef {
  bool flatten = true;
};

/// Marks the change from a spatial to a flat layout; the data is already flat, so it copies.
template <class T>
class Flatten final : public Layer<T> {
 public:
  Flatten(const FlattenDef&, Shape input) : size_(input.size()) {}
  static Shape output_shape(const FlattenDef&, const Params&, Shape input) {
    return {input.size(), 1, 1};
  }

  Shape output_shape() const override { return {size_, 1, 1}; }
  void forward(ConstRef<T> x, MutRef<T> y) override { y = x; }
  void backward(ConstRef<T>, ConstRef<T>, MutRef<T> dy, MutRef<T> dx, bool need_dx) override {
    if (need_dx) dx = dy;
  }

 private:
  int size_;
};

}  // namespace marl::nn

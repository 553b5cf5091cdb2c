#include "nn/conv2d.hpp"

#include <algorithm>

namespace marl::nn {

namespace {
int conv_extent(int size, int kernel, int stride, int padding) {
  return (size + 2 * padding - kernel) / stride + 1;
}

}  // namespace

template <class T>
Conv2D<T>::Conv2D(Def def, Shape input)
    : def_(def),
      input_(input),
      out_h_(conv_extent(input.height, def.kernel, def.stride, def.padding)),
      out_w_(conv_extent(input.width, def.kernel, def.stride, def.padding)),
      patch_(input.channels * def.kernel * def.kernel),
      positions_(out_h_ * out_w_),
      padded_{input.channels, input.height + 2 * def.padding, input.width + 2 * def.padding},
      fp_(kernels::whole_packets<T>(def.filters)),
      index_(kernels::ConvIndex::of(padded_.channels, padded_.height, padded_.width, def.kernel,
                                    def.stride)),
      finish_(def.activation == Activation::Relu        ? kernels::Finish::Relu
              : def.activation == Activation::LeakyRelu ? kernels::Finish::LeakyRelu
                                                        : kernels::Finish::Store),
      slope_(static_cast<T>(def.leaky_slope)) {
  const auto z = static_cast<std::size_t>(fp_);
  hwc_.resize(static_cast<std::size_t>(positions_) * z);
  dz_.resize(hwc_.size());
  if (def.padding > 0) image_.resize(static_cast<std::size_t>(padded_.size()));
  if (def.padding == 0) {
    channel_sums_.resize(static_cast<std::size_t>(input.channels) * z);
    folded_bias_.resize(z);
    dz_sums_.resize(z);
    constant_dw_.resize(static_cast<std::size_t>(input.channels) * z);
    constant_.resize(static_cast<std::size_t>(input.channels));
  }
  if (fp_ != def.filters) {
    wt_.resize(static_cast<std::size_t>(patch_ + 1) * z);
    dwt_.resize(static_cast<std::size_t>(patch_) * z);
  }
  if (def.stride == 1) {
    const int k = def.kernel;
    back_index_ =
        kernels::ConvIndex::of(def.filters, out_h_ + 2 * (k - 1), out_w_ + 2 * (k - 1), k, 1);
    cp_ = kernels::whole_packets<T>(input.channels);
    w_rotated_.resize(static_cast<std::size_t>(back_index_.patch() * cp_));
    dy_padded_.resize(
        static_cast<std::size_t>(def.filters * (out_h_ + 2 * (k - 1)) * (out_w_ + 2 * (k - 1))));
    dx_hwc_.resize(static_cast<std::size_t>(padded_.height * padded_.width * cp_));
  } else {
    // input_gradient_by_scatter's patch gradients and padded image.
    dx_hwc_.resize(static_cast<std::size_t>(patch_ * positions_));
    image_.resize(static_cast<std::size_t>(padded_.size()));
  }
}

template <class T>
double Conv2D<T>::scratch_size(const Def& d, Shape input, int) {
  const double out_h = conv_extent(input.height, d.kernel, d.stride, d.padding);
  const double out_w = conv_extent(input.width, d.kernel, d.stride, d.padding);
  const double positions = out_h * out_w, patch = double(input.channels) * d.kernel * d.kernel;
  const double fp = static_cast<double>(kernels::whole_packets<T>(d.filters));
  const double cp = static_cast<double>(kernels::whole_packets<T>(input.channels));
  const double padded_hw = double(input.height + 2 * d.padding) * (input.width + 2 * d.padding);
  // Its outputs and their gradients position-major, the padded image, the transposed weights,
  // and the input gradient's buffers: the padded image and rotated weights with stride 1, the
  // patch gradients (an im2col image) otherwise.
  double elements = 2 * positions * fp + padded_hw * input.channels + 2 * (patch + 1) * fp;
  if (d.stride == 1) {
    const double k = d.kernel;
    elements += d.filters * (out_h + 2 * (k - 1)) * (out_w + 2 * (k - 1)) + padded_hw * cp +
                k * k * d.filters * cp;
  } else {
    elements += patch * positions;
  }
  return elements;
}

template <class T>
Shape Conv2D<T>::output_shape(const Def& d, const Params& options, Shape input) {
  if (input.height + 2 * d.padding < d.kernel || input.width + 2 * d.padding < d.kernel) {
    options.fail("kernel", "a " + std::to_string(d.kernel) + "x" + std::to_string(d.kernel) +
                               " kernel does not fit the input of shape " + input.to_string() +
                               " (channels x height x width) with padding " +
                               std::to_string(d.padding));
  }
  return {d.filters, conv_extent(input.height, d.kernel, d.stride, d.padding),
          conv_extent(input.width, d.kernel, d.stride, d.padding)};
}

template <class T>
void Conv2D<T>::bind(T* params, T* grads) {
  w_ = params;
  dw_ = grads;
}

template <class T>
void Conv2D<T>::initialize(InitScheme scheme, Rng& rng) {
  const auto weights = static_cast<std::size_t>(def_.filters) * patch_;
  init_weights(scheme, patch_, def_.filters * def_.kernel * def_.kernel, w_, weights, rng);
  std::fill(w_ + weights, w_ + weights + def_.filters, T(0));
}

template <class T>
void Conv2D<T>::set_layouts(bool input_position_major, bool output_position_major) {
  input_pm_ = input_position_major;
  output_pm_ = output_position_major;
  const int k = def_.kernel;
  if (input_pm_) {
    index_ = kernels::ConvIndex::position_major(padded_.channels, padded_.height, padded_.width, k,
                                                def_.stride);
  }
  if (output_pm_) {
    back_index_ = kernels::ConvIndex::position_major(def_.filters, out_h_ + 2 * (k - 1),
                                                     out_w_ + 2 * (k - 1), k, 1);
  }
}

template <class T>
const T* Conv2D<T>::padded(const T* x) {
  const int p = def_.padding;
  if (p == 0) return x;
  const int H = input_.height, W = input_.width, Hp = padded_.height, Wp = padded_.width;
  std::fill(image_.begin(), image_.end(), T(0));
  if (input_pm_) {
    const int C = input_.channels;
    for (int h = 0; h < H; ++h) {
      std::copy(x + h * W * C, x + (h + 1) * W * C, image_.data() + ((h + p) * Wp + p) * C);
    }
    return image_.data();
  }
  for (int c = 0; c < input_.channels; ++c) {
    for (int h = 0; h < H; ++h) {
      const T* row = x + (c * H + h) * W;
      std::copy(row, row + W, image_.data() + (c * Hp + h + p) * Wp + p);
    }
  }
  return image_.data();
}

template <class T>
const T* Conv2D<T>::packed_weights() {
  const int F = def_.filters;
  if (fp_ == F) return w_;  // (filters x patch) column-major is (patch x filters) row-major
  std::fill(wt_.begin(), wt_.end(), T(0));
  for (int r = 0; r <= patch_; ++r) {  // the last row is the bias
    std::copy(w_ + r * F, w_ + (r + 1) * F, wt_.data() + r * fp_);
  }
  return wt_.data();
}

template <class T>
bool Conv2D<T>::find_constant_channels(const T* image, Eigen::Index s) {
  // The padding makes a constant plane vary at its edges; a position-major input is a layer's
  // output, whose planes are seldom constant.
  if (def_.padding > 0 || input_pm_) return false;
  const int HW = input_.height * input_.width;
  const auto C = static_cast<std::size_t>(input_.channels);
  bool any = false;
  for (std::size_t c = 0; c < C; ++c) {
    constant_[c] = kernels::all_equal(image + c * HW, HW);
    any = any || constant_[c];
  }
  const auto at = static_cast<std::size_t>(s) * C;
  if (constant_of_samples_.size() < at + C) constant_of_samples_.resize(at + C);
  std::copy(constant_.begin(), constant_.end(), constant_of_samples_.begin() + at);
  return any;
}

template <class T>
bool Conv2D<T>::recall_constant_channels(Eigen::Index s) {
  if (def_.padding > 0 || input_pm_) return false;
  const auto C = static_cast<std::size_t>(input_.channels);
  const auto from = constant_of_samples_.begin() + static_cast<std::ptrdiff_t>(s) * C;
  std::copy(from, from + static_cast<std::ptrdiff_t>(C), constant_.begin());
  return std::find(constant_.begin(), constant_.end(), char{1}) != constant_.end();
}

template <class T>
const kernels::ConvIndex& Conv2D<T>::varying_index() {
  if (varying_cached_ && constant_ == varying_of_) return varying_index_;
  const int kk = def_.kernel * def_.kernel;
  varying_index_.offsets.clear();
  for (int c = 0; c < input_.channels; ++c) {
    if (constant_[static_cast<std::size_t>(c)]) continue;
    for (int r = c * kk; r < (c + 1) * kk; ++r) {
      varying_index_.offsets.push_back(index_.offsets[static_cast<std::size_t>(r)]);
    }
  }
  varying_index_.bases = index_.bases;
  varying_of_ = constant_;
  varying_cached_ = true;
  varying_wt_valid_ = false;
  return varying_index_;
}

template <class T>
void Conv2D<T>::correlate_sample(const T* image, Eigen::Index s, const T* wt, const T* bias,
                                 T* out) {
  if (!find_constant_channels(image, s))
    return kernels::correlate(index_, image, wt, bias, fp_, out, finish_, slope_);
  const int kk = def_.kernel * def_.kernel, HW = input_.height * input_.width;
  const kernels::ConvIndex& index = varying_index();
  if (!varying_wt_valid_) {
    varying_wt_.clear();
    for (int c = 0; c < input_.channels; ++c) {
      if (!constant_[static_cast<std::size_t>(c)]) {
        varying_wt_.insert(varying_wt_.end(), wt + c * kk * fp_, wt + (c + 1) * kk * fp_);
      }
    }
    varying_wt_valid_ = true;
  }
  if (!channel_sums_valid_) {
    std::fill(channel_sums_.begin(), channel_sums_.end(), T(0));
    for (int r = 0; r < patch_; ++r) {
      T* sums = channel_sums_.data() + (r / kk) * fp_;
      for (Eigen::Index f = 0; f < fp_; ++f) sums[f] += wt[r * fp_ + f];
    }
    channel_sums_valid_ = true;
  }
  std::copy(bias, bias + fp_, folded_bias_.begin());
  for (int c = 0; c < input_.channels; ++c) {
    if (!constant_[static_cast<std::size_t>(c)]) continue;
    const T v = image[c * HW];
    const T* sums = channel_sums_.data() + c * fp_;
    for (Eigen::Index f = 0; f < fp_; ++f) folded_bias_[static_cast<std::size_t>(f)] += v * sums[f];
  }
  kernels::correlate(index, image, varying_wt_.data(), folded_bias_.data(), fp_, out, finish_,
                     slope_);
}

template <class T>
void Conv2D<T>::add_weight_gradient(const T* image, Eigen::Index s, const T* dz, T* dwt) {
  if (!recall_constant_channels(s))
    return kernels::add_weight_gradient(index_, image, dz, fp_, dwt);
  if (varying_dwt_open_ && constant_ != varying_of_) flush_varying_gradient(dwt);
  const kernels::ConvIndex& index = varying_index();
  if (!varying_dwt_open_) {
    varying_dwt_.assign(static_cast<std::size_t>(index.patch() * fp_), T(0));
    varying_dwt_open_ = true;
  }
  kernels::add_weight_gradient(index, image, dz, fp_, varying_dwt_.data());
  std::fill(dz_sums_.begin(), dz_sums_.end(), T(0));
  for (int p = 0; p < positions_; ++p) {
    for (Eigen::Index f = 0; f < fp_; ++f) dz_sums_[static_cast<std::size_t>(f)] += dz[p * fp_ + f];
  }
  // Per channel for now; backward spreads the sums over the channel's kernel elements once.
  const int HW = input_.height * input_.width;
  for (int c = 0; c < input_.channels; ++c) {
    if (!constant_[static_cast<std::size_t>(c)]) continue;
    const T v = image[c * HW];
    T* sums = constant_dw_.data() + c * fp_;
    for (Eigen::Index f = 0; f < fp_; ++f) sums[f] += v * dz_sums_[static_cast<std::size_t>(f)];
  }
}

template <class T>
void Conv2D<T>::flush_varying_gradient(T* dwt) {
  if (!varying_dwt_open_) return;
  const int kk = def_.kernel * def_.kernel;
  const T* from = varying_dwt_.data();
  for (int c = 0; c < input_.channels; ++c) {
    if (varying_of_[static_cast<std::size_t>(c)]) continue;
    T* to = dwt + c * kk * fp_;
    for (Eigen::Index i = 0; i < kk * fp_; ++i) to[i] += *from++;
  }
  varying_dwt_open_ = false;
}

template <class T>
void Conv2D<T>::forward(ConstRef<T> x, MutRef<T> y) {
  const T* wt = packed_weights();
  const T* bias = wt + static_cast<std::size_t>(patch_) * fp_;
  // The weights may have changed since the last forward: what is made from them is made again
  // when a sample first needs it.
  channel_sums_valid_ = varying_wt_valid_ = false;
  const int F = def_.filters;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    T* out = y.col(s).data();
    // A position-major output with whole packets of filters is the kernel's own layout.
    if (output_pm_ && fp_ == F) {
      correlate_sample(padded(x.col(s).data()), s, wt, bias, out);
      continue;
    }
    correlate_sample(padded(x.col(s).data()), s, wt, bias, hwc_.data());
    if (!output_pm_) {
      kernels::to_channel_major(hwc_.data(), F, positions_, fp_, out);
      continue;
    }
    for (int p = 0; p < positions_; ++p) std::copy_n(hwc_.data() + p * fp_, F, out + p * F);
  }
  // ReLU and leaky ReLU were applied as the kernel stored.
  if (finish_ == kernels::Finish::Store) {
    apply_activation<T>(def_.activation, static_cast<T>(def_.leaky_slope), y);
  }
}

template <class T>
void Conv2D<T>::backward(ConstRef<T> x, ConstRef<T> y, MutRef<T> dy, MutRef<T> dx, bool need_dx) {
  multiply_by_derivative<T>(def_.activation, static_cast<T>(def_.leaky_slope), y, dy);
  const int F = def_.filters;
  T* dwt = fp_ == F ? dw_ : dwt_.data();
  if (fp_ != F) std::fill(dwt_.begin(), dwt_.end(), T(0));
  std::fill(constant_dw_.begin(), constant_dw_.end(), T(0));
  Eigen::Map<Vector<T>> db(dw_ + static_cast<std::size_t>(F) * patch_, F);
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const T* g = dy.col(s).data();
    const T* dz = dz_.data();
    if (!output_pm_) {
      db += Eigen::Map<const Matrix<T>>(g, positions_, F).colwise().sum().transpose();
      kernels::to_position_major(g, F, positions_, fp_, dz_.data());
    } else {
      db += Eigen::Map<const Matrix<T>>(g, F, positions_).rowwise().sum();
      if (fp_ == F) {
        dz = g;
      } else {
        for (int p = 0; p < positions_; ++p) std::copy_n(g + p * F, F, dz_.data() + p * fp_);
      }
    }
    add_weight_gradient(padded(x.col(s).data()), s, dz, dwt);
  }
  flush_varying_gradient(dwt);
  if (def_.padding == 0) {
    const int kk = def_.kernel * def_.kernel;
    for (int r = 0; r < patch_; ++r) {
      const T* sums = constant_dw_.data() + (r / kk) * fp_;
      for (Eigen::Index f = 0; f < fp_; ++f) dwt[r * fp_ + f] += sums[f];
    }
  }
  if (fp_ != F) {
    for (int r = 0; r < patch_; ++r) {
      for (int f = 0; f < F; ++f) dw_[r * F + f] += dwt_[r * fp_ + f];
    }
  }
  if (!need_dx) return;
  if (def_.stride == 1) {
    input_gradient_by_correlation(dy, dx);
  } else {
    input_gradient_by_scatter(dy, dx);
  }
}

template <class T>
void Conv2D<T>::input_gradient_by_correlation(MutRef<T> dy, MutRef<T> dx) {
  const int F = def_.filters, C = input_.channels, k = def_.kernel;
  // w_rotated(r', c) with r' = (f, a, b) over the output gradient's channels: W(f, c, k-1-a,
  // k-1-b).
  std::fill(w_rotated_.begin(), w_rotated_.end(), T(0));
  for (int f = 0; f < F; ++f) {
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) {
        T* row = w_rotated_.data() + ((f * k + a) * k + b) * cp_;
        for (int c = 0; c < C; ++c) {
          row[c] = w_[f + ((c * k + k - 1 - a) * k + k - 1 - b) * F];
        }
      }
    }
  }
  const int Hg = out_h_ + 2 * (k - 1), Wg = out_w_ + 2 * (k - 1);
  const int Wp = padded_.width, p = def_.padding, H = input_.height, W = input_.width;
  std::fill(dy_padded_.begin(), dy_padded_.end(), T(0));
  for (Eigen::Index s = 0; s < dy.cols(); ++s) {
    const T* g = dy.col(s).data();
    if (output_pm_) {
      for (int h = 0; h < out_h_; ++h) {
        std::copy_n(g + h * out_w_ * F, out_w_ * F,
                    dy_padded_.data() + ((h + k - 1) * Wg + k - 1) * F);
      }
    } else {
      for (int f = 0; f < F; ++f) {
        for (int h = 0; h < out_h_; ++h) {
          const T* row = g + (f * out_h_ + h) * out_w_;
          std::copy(row, row + out_w_, dy_padded_.data() + (f * Hg + h + k - 1) * Wg + k - 1);
        }
      }
    }
    T* out = dx.col(s).data();
    // Unpadded, with whole packets of channels, a position-major input's gradient is the
    // kernel's own output.
    if (input_pm_ && p == 0 && cp_ == C) {
      kernels::correlate<T>(back_index_, dy_padded_.data(), w_rotated_.data(), nullptr, cp_, out);
      continue;
    }
    kernels::correlate<T>(back_index_, dy_padded_.data(), w_rotated_.data(), nullptr, cp_,
                          dx_hwc_.data());
    // dx_hwc is position-major over the padded input; the padding's gradients are dropped.
    if (input_pm_) {
      for (int h = 0; h < H; ++h) {
        for (int w = 0; w < W; ++w) {
          std::copy_n(dx_hwc_.data() + ((h + p) * Wp + w + p) * cp_, C, out + (h * W + w) * C);
        }
      }
      continue;
    }
    if (p == 0) {
      kernels::to_channel_major(dx_hwc_.data(), C, H * W, cp_, out);
      continue;
    }
    for (int h = 0; h < H; ++h) {
      for (int w = 0; w < W; ++w) {
        const T* at = dx_hwc_.data() + ((h + p) * Wp + w + p) * cp_;
        for (int c = 0; c < C; ++c) out[(c * H + h) * W + w] = at[c];
      }
    }
  }
}

template <class T>
void Conv2D<T>::input_gradient_by_scatter(MutRef<T> dy, MutRef<T> dx) {
  const int F = def_.filters, H = input_.height, W = input_.width, p = def_.padding;
  const int Wp = padded_.width;
  const Eigen::Map<const Matrix<T>> w(w_, F, patch_);
  Eigen::Map<Matrix<T>> dcols(dx_hwc_.data(), patch_, positions_);
  Buffer& image = image_;
  for (Eigen::Index s = 0; s < dy.cols(); ++s) {
    // dcols (patch x positions) = W^T dz, with dz the channel-major gradient (positions x F).
    dcols.noalias() =
        w.transpose() * Eigen::Map<const Matrix<T>>(dy.col(s).data(), positions_, F).transpose();
    std::fill(image.begin(), image.end(), T(0));
    for (int q = 0; q < positions_; ++q) {
      const int base = index_.bases[static_cast<std::size_t>(q)];
      for (int r = 0; r < patch_; ++r) {
        image[static_cast<std::size_t>(index_.offsets[static_cast<std::size_t>(r)] + base)] +=
            dcols(r, q);
      }
    }
    T* out = dx.col(s).data();
    for (int c = 0; c < input_.channels; ++c) {
      for (int h = 0; h < H; ++h) {
        const T* row = image.data() + (c * padded_.height + h + p) * Wp + p;
        std::copy(row, row + W, out + (c * H + h) * W);
      }
    }
  }
}

template class Conv2D<float>;
template class Conv2D<double>;

namespace {
const Fields<ConvDef>& conv_fields() {
  static const Fields<ConvDef> fields = [] {
    Fields<ConvDef> f;
    f.add("conv", &ConvDef::filters, "number of filters").in_range(1, 1e5).required();
    f.add("kernel", &ConvDef::kernel, "kernel height and width").in_range(1, 1e3);
    f.add("stride", &ConvDef::stride, "step between kernel positions").in_range(1, 1e3);
    f.add("padding", &ConvDef::padding, "zero padding on every side").in_range(0, 1e3);
    f.choice("activation", &ConvDef::activation, activation_choices(), "activation function");
    f.add("leaky_slope", &ConvDef::leaky_slope, "slope of leaky_relu below zero")
        .greater_than(0)
        .less_than(1);
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered = LayerRegistry::global().add(
    LayerRegistry::component("conv", "2-D convolution over a channels x height x width input",
                             conv_fields(), &make_layer_builder<Conv2D, ConvDef>));
}  // namespace

}  // namespace marl::nn
